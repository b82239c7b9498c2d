"""Reading DIR/sweep.csv (written by `shearlab sweep`) into the points the figures draw, and
naming each point's regime."""
import os

import numpy as np
import pandas as pd

# The columns every figure may use; a sweep.csv without one of them is not a sweep table.
REQUIRED = ["point", "status", "steady", "mu_p", "J_set", "J", "mu", "phi", "L", "chi",
            "cont_visc_ratio"]
NUMERIC = ["mu_p", "J_set", "N", "seed", "strain", "mu", "mu_err", "phi", "phi_err", "J", "J_err",
           "L", "L_err", "L_T", "L_T_err", "L_R", "L_R_err", "chi", "chi_err", "z", "z_err", "p",
           "p_err", "Dt_visc", "Dt_visc_err", "Dt_cont", "Dt_cont_err", "Dt_slid", "Dt_slid_err",
           "Dt_roll", "Dt_roll_err", "cont_visc_ratio", "cont_visc_ratio_err", "roll_slid_ratio",
           "roll_slid_ratio_err", "energy_residual", "wall_seconds", "particle_steps"]

FRICTIONLESS, SLIDING, ROLLING = "Frictionless", "Frictional Sliding", "Rolling"
# Viscous-dominated points are Frictionless while most contacts slide and Rolling once most do
# not: the study's two viscous regimes differ by the contact network (chi ~ 1 against chi <
# 0.03 for mu_p >~ 1), and the crossover between them has no sharper definition.
CHI_ROLLING = 0.5


class SweepTableError(Exception):
    """DIR holds no readable sweep table."""


def read_sweep(directory):
    """All rows of DIR/sweep.csv with numbers as floats and `steady` as a bool."""
    path = os.path.join(directory, "sweep.csv")
    if not os.path.isdir(directory):
        raise SweepTableError(f"'{directory}' is not a folder (expected a sweep's output "
                              "folder holding sweep.csv, written by `shearlab sweep SWEEP.json "
                              "--out DIR`)")
    if not os.path.isfile(path):
        raise SweepTableError(f"'{directory}' holds no sweep.csv (written by `shearlab sweep "
                              "SWEEP.json --out DIR`)")
    try:
        table = pd.read_csv(path, dtype=str, keep_default_na=False)
    except Exception as e:  # pandas raises several kinds for a malformed file
        raise SweepTableError(f"cannot read {path}: {e}") from e
    missing = [c for c in REQUIRED if c not in table.columns]
    if missing:
        raise SweepTableError(f"{path} lacks the columns {', '.join(missing)}")
    for column in NUMERIC:
        if column in table.columns:
            table[column] = pd.to_numeric(table[column], errors="coerce")
        else:
            table[column] = np.nan
    table["steady"] = table["steady"].str.strip().str.lower() == "true"
    table["status"] = table["status"].str.strip()
    return table


def finished(table):
    """The points that ran to the end and have a measured J: the ones a figure can place."""
    done = table[(table["status"] == "done") & np.isfinite(table["J"]) & (table["J"] > 0)]
    return done.copy()


def regime(row):
    """The regime of one point: Frictional Sliding where contacts dissipate more than the
    fluid (D_cont / D_visc > 1, the study's boundary), else Frictionless or Rolling by chi
    (by mu_p <= 0.1 when chi is missing). None when the ratio is missing."""
    ratio = row["cont_visc_ratio"]
    if not np.isfinite(ratio):
        return None
    if ratio > 1:
        return SLIDING
    chi = row["chi"]
    if np.isfinite(chi):
        return FRICTIONLESS if (row["mu_p"] == 0 or chi >= CHI_ROLLING) else ROLLING
    return FRICTIONLESS if row["mu_p"] <= 0.1 else ROLLING


def with_regimes(points):
    points = points.copy()
    points["regime"] = [regime(r) for _, r in points.iterrows()]
    return points


def by_mu_p(points):
    """(mu_p, rows sorted by J) for each friction coefficient, in increasing mu_p."""
    return [(float(m), g.sort_values("J")) for m, g in points.groupby("mu_p", sort=True)]
