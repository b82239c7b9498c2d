#!/usr/bin/python3
"""The viscous-to-inertial crossover figure of docs/validation.md from the runs of
bench/inertial_crossover.sh (one folder rho_<density> per density, plus an overdamped run of
the same scene): against I / (C_d J), (a) the shares of the dissipation D~_visc, D~_cont and
D~_coll in mu, (b) mu and phi, with the overdamped run as a band, and (c) the ratio of the
study's estimate (C_d J + I) L^2 + 2 mu_p chi L_T to the measured mu. Error bars are the
summaries' standard errors over blocks.

    /usr/bin/python3 tools/inertial_figure.py OUT.png RUNS_DIR [OVERDAMPED_DIR]

Needs Debian's python3-matplotlib and python3-numpy."""
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PHI_C = 0.80  # assumed for C_d, as in bench/inertial_crossover.sh
C_D = 28 * (3 * math.pi / (1 - 0.76)) * PHI_C / (3 * math.pi)


def value(summary, key):
    v = summary.get(key)
    if not isinstance(v, dict) or v.get("mean") is None:
        return math.nan, math.nan
    err = v.get("error")
    return v["mean"], (math.nan if err is None else err)


def ratio(a, b):
    return a / b if b else math.nan


def load(runs_dir):
    rows = []
    for path in glob.glob(os.path.join(runs_dir, "rho_*", "summary.json")):
        s = json.load(open(path))
        rho = float(os.path.basename(os.path.dirname(path))[4:])
        r = {k: value(s, k) for k in ("mu", "phi", "J", "I", "L", "chi", "L_T", "Dt_visc",
                                      "Dt_cont", "Dt_coll")}
        r["rho"] = rho
        r["steady"] = bool(s["steady_state"].get("reached"))
        r["mu_p"] = s.get("parameters", {}).get("mu_p", math.nan)
        rows.append(r)
    rows.sort(key=lambda r: r["rho"])
    return rows


def main(argv):
    if len(argv) not in (3, 4):
        sys.exit(__doc__)
    out, runs_dir = argv[1], argv[2]
    rows = load(runs_dir)
    if not rows:
        sys.exit(f"inertial_figure: no rho_*/summary.json in {runs_dir}")
    od = None
    if len(argv) == 4:
        path = os.path.join(argv[3], "summary.json")
        if not os.path.exists(path):
            sys.exit(f"inertial_figure: no overdamped summary {path}")
        od = json.load(open(path))

    x = np.array([ratio(r["I"][0], C_D * r["J"][0]) for r in rows])
    steady = np.array([r["steady"] for r in rows])
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))

    ax = axes[0]
    for key, label, colour in (("Dt_visc", r"$\tilde D_{visc}$", "tab:blue"),
                               ("Dt_cont", r"$\tilde D_{cont}$", "tab:orange"),
                               ("Dt_coll", r"$\tilde D_{coll}$", "tab:red")):
        m = np.array([ratio(r[key][0], r["mu"][0]) for r in rows])
        # Relative errors add in quadrature; a share can be negative (D_visc far from affine).
        e = np.array([abs(m_) * math.hypot(ratio(r[key][1], r[key][0]), ratio(r["mu"][1], r["mu"][0]))
                      for m_, r in zip(m, rows)])
        e = np.nan_to_num(e)
        ax.errorbar(x, m, yerr=e, marker="o", color=colour, label=label + r" / $\mu$", capsize=3)
    ax.axvline(1.0, color="grey", ls=":", lw=1)
    ax.set_xscale("log")
    ax.set_xlabel(r"$I / (C_d J)$")
    ax.set_ylabel(r"share of $\mu$")
    ax.set_title("(a) where the power goes")
    ax.legend(fontsize=9)

    ax = axes[1]
    mu = np.array([r["mu"][0] for r in rows])
    mue = np.array([r["mu"][1] for r in rows])
    phi = np.array([r["phi"][0] for r in rows])
    phie = np.array([r["phi"][1] for r in rows])
    ax.errorbar(x, mu, yerr=mue, marker="o", color="tab:blue", label=r"$\mu$", capsize=3)
    ax.scatter(x[~steady], mu[~steady], s=120, facecolors="none", edgecolors="k",
               label="not steady (second half)")
    ax.set_xscale("log")
    ax.set_xlabel(r"$I / (C_d J)$")
    ax.set_ylabel(r"$\mu$", color="tab:blue")
    twin = ax.twinx()
    twin.errorbar(x, phi, yerr=phie, marker="s", color="tab:green", label=r"$\phi$", capsize=3)
    twin.set_ylabel(r"$\phi$", color="tab:green")
    if od:
        for axis, key, colour in ((ax, "mu", "tab:blue"), (twin, "phi", "tab:green")):
            m, e = value(od, key)
            axis.axhspan(m - e, m + e, color=colour, alpha=0.15)
            axis.axhline(m, color=colour, ls="--", lw=1)
    ax.set_title(r"(b) $\mu$ and $\phi$ (bands: overdamped, $\pm$ 1 s.e.)")
    ax.legend(loc="center left", fontsize=9)

    ax = axes[2]
    ratios = []
    for r in rows:
        est = (C_D * r["J"][0] + r["I"][0]) * r["L"][0] ** 2 + 2 * r["mu_p"] * r["chi"][0] * r["L_T"][0]
        ratios.append(ratio(est, r["mu"][0]))
    ax.plot(x, ratios, marker="o", color="k")
    ax.set_xscale("log")
    ax.set_ylim(0, max(2.5, np.nanmax(ratios) * 1.1 if np.isfinite(ratios).any() else 2.5))
    ax.axhline(1.0, color="grey", ls=":", lw=1)
    ax.set_xlabel(r"$I / (C_d J)$")
    ax.set_ylabel(r"$[(C_d J + I) L^2 + 2 \mu_p \chi L_T] / \mu$")
    ax.set_title("(c) the study's estimate over the measured $\\mu$")

    J = rows[0]["J"][0]
    fig.suptitle(f"Viscous to inertial: mu_p = {rows[0]['mu_p']}, J = {J:.2g}, "
                 f"C_d = {C_D:.0f} (phi_c = {PHI_C} assumed)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(f"inertial_figure: {out} ({len(rows)} densities)")


if __name__ == "__main__":
    main(sys.argv)
