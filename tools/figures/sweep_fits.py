"""Every fitted number of a sweep (what fits.json holds and the figures print): J_c per mu_p and
its scaling with mu_p, phi_c and mu_c per mu_p, and the exponents of L, chi, L_T / L, L_R / L
and phi_c - phi, per mu_p and regime. Only points that met the steady criterion are fitted."""
import numpy as np

import fitting
from sweep_table import SLIDING, by_mu_p

VISCOUS_GROUP, SLIDING_GROUP = "viscous", "sliding"


def key(mu_p):
    """mu_p as a fits.json key: 0.3 -> "0.3"."""
    return f"{mu_p:g}"


def groups(rows):
    """The rows of one mu_p split as the study's guide slopes are: viscous-dominated
    (Frictionless, Rolling) and Frictional Sliding."""
    return {VISCOUS_GROUP: rows[rows["regime"].notna() & (rows["regime"] != SLIDING)],
            SLIDING_GROUP: rows[rows["regime"] == SLIDING]}


def ratio_err(a, a_err, b, b_err):
    """Standard error of a / b from independent relative errors (the block errors of L, L_T
    and L_R are correlated in truth: this is an estimate, not a bound)."""
    return np.abs(a / b) * np.sqrt((a_err / a) ** 2 + (b_err / b) ** 2)


def per_mu_p(rows):
    J = rows["J"].to_numpy()
    out = {"J_c": fitting.regime_boundary(J, rows["cont_visc_ratio"].to_numpy()),
           "J_c_crossings": fitting.boundary_crossings(J, rows["cont_visc_ratio"].to_numpy()),
           "points": int(len(rows))}
    phi = fitting.phi_c_fit(J, rows["phi"].to_numpy(), rows["phi_err"].to_numpy())
    out["phi_c"] = phi
    mu = fitting.critical_law(J, rows["mu"].to_numpy(), rows["mu_err"].to_numpy(), sign=+1.0)
    out["mu_c"] = None if mu is None else {"mu_c": mu["y_c"], "mu_c_err": mu["y_c_err"],
                                            "a": mu["a"], "gamma_mu": mu["b"],
                                            "gamma_mu_err": mu["b_err"], "n": mu["n"]}
    split = groups(rows)
    out["L_exponent"] = {g: fitting.power_law(r["J"], r["L"], r["L_err"]) for g, r in split.items()}
    out["chi_exponent"] = {"all": fitting.power_law(J, rows["chi"], rows["chi_err"]),
                           **{g: fitting.power_law(r["J"], r["chi"], r["chi_err"])
                              for g, r in split.items()}}
    lt = rows["L_T"] / rows["L"]
    lt_err = ratio_err(rows["L_T"], rows["L_T_err"], rows["L"], rows["L_err"])
    out["L_T_over_L_exponent"] = {g: fitting.power_law(r["J"], lt[r.index], lt_err[r.index])
                                  for g, r in split.items()}
    lr = rows["L_R"] / rows["L"]
    lr_err = ratio_err(rows["L_R"], rows["L_R_err"], rows["L"], rows["L_err"])
    out["L_R_over_L_vs_L_exponent"] = fitting.power_law(rows["L"], lr, lr_err)
    if phi is not None:
        gap = phi["phi_c"] - rows["phi"]
        out["gamma_phi"] = {"all": {"exponent": phi["gamma_phi"],
                                    "exponent_err": phi["gamma_phi_err"], "n": phi["n"]},
                            **{g: fitting.power_law(r["J"], gap[r.index], r["phi_err"])
                               for g, r in split.items()}}
    else:
        out["gamma_phi"] = None
    return out


def j_c_scaling(j_cs):
    """J_c ~ mu_p^k on the small-mu_p side of the dome (mu_p up to the one of the largest J_c);
    the study finds k = 2. None with fewer than 3 such mu_p."""
    pts = sorted((m, j) for m, j in j_cs.items() if m > 0 and j is not None)
    if not pts:
        return None
    peak = max(range(len(pts)), key=lambda k: pts[k][1])
    rising = pts[: peak + 1]
    fit = fitting.power_law([m for m, _ in rising], [j for _, j in rising])
    if fit is not None:
        fit["mu_p_range"] = [rising[0][0], rising[-1][0]]
        fit["study"] = "J_c ~ 4 mu_p^2 / (C_d mu_c): exponent 2"
    return fit


def sweep_fits(steady_points):
    """{"per_mu_p": {key: per_mu_p(...)}, "J_c": {key: J_c}, "phi_c": {key: phi_c},
    "J_c_scaling": ...} from the steady points (with their "regime" column)."""
    detail = {m: per_mu_p(rows) for m, rows in by_mu_p(steady_points)}
    return {
        "per_mu_p": {key(m): d for m, d in detail.items()},
        "J_c": {key(m): d["J_c"] for m, d in detail.items()},
        "phi_c": {key(m): (d["phi_c"]["phi_c"] if d["phi_c"] else None) for m, d in detail.items()},
        "J_c_scaling": j_c_scaling({m: d["J_c"] for m, d in detail.items()}),
    }
