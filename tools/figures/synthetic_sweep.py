#!/usr/bin/python3
"""A synthetic DIR/sweep.csv (and sweep.json) with known answers, for testing the figures
without running a sweep:

    /usr/bin/python3 tools/figures/synthetic_sweep.py OUT_DIR [--mu-p 0,0.1,1] [--noise 0.01]

Every observable follows a stated law (below), multiplied by log-normal noise of relative
size --noise; OUT_DIR/truth.json holds the exact J_c, phi_c and exponents the fits should
recover. One extra failed point and one not-steady point test that the figures leave them
out of the fits."""
import argparse
import json
import math
import os

import numpy as np

COLUMNS = ("point,chain,status,steady,mu_p,J_set,N,seed,strain,mu,mu_err,phi,phi_err,J,J_err,L,"
           "L_err,L_T,L_T_err,L_R,L_R_err,chi,chi_err,z,z_err,p,p_err,Dt_visc,Dt_visc_err,Dt_cont,"
           "Dt_cont_err,Dt_slid,Dt_slid_err,Dt_roll,Dt_roll_err,cont_visc_ratio,"
           "cont_visc_ratio_err,roll_slid_ratio,roll_slid_ratio_err,energy_residual,wall_seconds,"
           "particle_steps,dir").split(",")

GAMMA_PHI, GAMMA_MU = 0.35, 0.4
RATIO_SLOPE = -0.5  # D_cont / D_visc = (J / J_c)^RATIO_SLOPE: exactly 1 at J_c


def j_c(mu_p):
    """The boundary: ~ 0.02 mu_p^2 at small mu_p (the study's J_c ~ mu_p^2), a dome peaking
    near 1e-3 at mu_p ~ 0.4."""
    return 0.02 * mu_p**2 / (1 + (mu_p / 0.3) ** 2.5)


def phi_c(mu_p):
    return 0.84 - 0.05 * mu_p / (mu_p + 0.3)


def mu_c(mu_p):
    return 0.1 + 0.3 * mu_p / (mu_p + 0.3)


def point(mu_p, J):
    """The exact observables of one point."""
    sliding = mu_p > 0 and J < j_c(mu_p)
    ratio = 1e-3 if mu_p == 0 else (J / j_c(mu_p)) ** RATIO_SLOPE
    # L ~ J^-1/2 where viscous, J^-1/3 below J_c (continuous at J_c).
    L = 0.5 * J**-0.5 if not sliding else 0.5 * j_c(mu_p) ** -0.5 * (J / j_c(mu_p)) ** (-1 / 3)
    chi = 1.0 if mu_p == 0 else J**0.1 / (1 + (mu_p / 0.2) ** 2)
    mu = mu_c(mu_p) + J**GAMMA_MU
    rs = 0.5 * mu_p / (1 + mu_p)
    d_visc = mu / (1 + ratio)
    d_cont = mu - d_visc
    return {
        "mu": mu, "phi": phi_c(mu_p) - 0.4 * J**GAMMA_PHI, "J": J, "L": L,
        "L_T": L * (0.5 * J**0.3 if sliding else 0.8),
        "L_R": L * L ** (-0.5 * mu_p / (mu_p + 0.1)), "chi": chi, "z": 3.0 + mu_p / (1 + mu_p),
        "p": 1e-3, "Dt_visc": d_visc, "Dt_cont": d_cont, "Dt_slid": d_cont / (1 + rs),
        "Dt_roll": d_cont * rs / (1 + rs), "cont_visc_ratio": ratio, "roll_slid_ratio": rs,
    }


def write(out, mu_ps, Js, noise=0.01, seed=1, extras=True):
    rng = np.random.default_rng(seed)
    os.makedirs(out, exist_ok=True)
    rows = []

    def add(mu_p, J_set, chain, status="done", steady=True):
        k = len(rows)
        row = {c: "" for c in COLUMNS}
        row.update(point=k, chain=chain, status=status, steady="true" if steady else "false",
                   mu_p=f"{mu_p:g}", J_set=f"{J_set:g}", N=1000, seed=seed, strain=20,
                   dir=f"points/p{k:03d}")
        if status == "done":
            exact = point(mu_p, J_set)
            for key, v in exact.items():
                # phi and mu carry absolute noise (their differences matter); the rest relative.
                noisy = (v + noise * 0.01 * rng.normal() if key in ("phi",)
                         else v * math.exp(noise * rng.normal()))
                row[key] = f"{noisy:.8g}"
                err = noise * 0.01 if key == "phi" else noise * abs(v)
                row[key + "_err"] = f"{err:.4g}" if steady else ""
            row.update(energy_residual="0.002", wall_seconds="12.5", particle_steps="1e8")
        rows.append(row)

    for chain, mu_p in enumerate(mu_ps):
        for J in sorted(Js, reverse=True):
            add(mu_p, J, chain)
    if extras:
        add(mu_ps[0], min(Js) / 3, len(mu_ps), status="failed", steady=False)
        add(mu_ps[-1], min(Js) / 3, len(mu_ps) + 1, steady=False)
    with open(os.path.join(out, "sweep.csv"), "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        for r in rows:
            f.write(",".join(str(r[c]) for c in COLUMNS) + "\n")
    with open(os.path.join(out, "sweep.json"), "w") as f:
        json.dump({"points": rows}, f, indent=1)
    truth = {
        "J_c": {f"{m:g}": (j_c(m) if m > 0 and min(Js) < j_c(m) < max(Js) else None)
                for m in mu_ps},
        "phi_c": {f"{m:g}": phi_c(m) for m in mu_ps},
        "gamma_phi": GAMMA_PHI, "L_exponent_viscous": -0.5, "L_exponent_sliding": -1 / 3,
        "chi_exponent": 0.1, "noise": noise,
    }
    with open(os.path.join(out, "truth.json"), "w") as f:
        json.dump(truth, f, indent=1)
    return truth


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--mu-p", default="0,0.01,0.1,0.3,1,10",
                    help="comma-separated friction coefficients")
    ap.add_argument("--j", default="1e-1,3e-2,1e-2,3e-3,1e-3,3e-4,1e-4,3e-5,1e-5",
                    help="comma-separated imposed viscous numbers")
    ap.add_argument("--noise", type=float, default=0.01)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-extras", action="store_true", help="no failed / not-steady points")
    a = ap.parse_args()
    write(a.out, [float(v) for v in a.mu_p.split(",")], [float(v) for v in a.j.split(",")],
          a.noise, a.seed, not a.no_extras)


if __name__ == "__main__":
    main()
