#!/usr/bin/python3
"""The accuracy-vs-cost map from a sweep that moves one knob at a time away from the defaults
(presets/sweep-accuracy-quick.json): for each knob, every setting's steady-state mu, phi, L and
chi with their errors, the deviation from the knob's finest setting (dt_factor and Delta: the
smallest; N and the window: the largest; an integrator: the default explicit step at the
point's Delta), and the cost
(wall time, particle-steps per second). Writes OUT/accuracy.md (the table), OUT/accuracy.json
and OUT/accuracy.png (|deviation| of mu and phi against wall time, one curve per knob).

    /usr/bin/python3 tools/accuracy_map.py SWEEP_DIR OUT_DIR

Needs Debian's python3-matplotlib and python3-numpy."""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DEFAULTS = {"dt_factor": 0.1, "Delta": 1e-3, "N": 1000, "strain": 14, "seed": 7,
            "integrator": "overdamped_explicit"}
# The finest setting of each knob: the reference its other settings are measured against.
# The seed has no finest setting: its points measure how far independent runs of one scene
# scatter, the yardstick for every other knob's deviation; the base point is its reference.
FINEST = {"dt_factor": min, "Delta": min, "N": max, "strain": max}
OBSERVABLES = ("mu", "phi", "L", "chi")


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def strict(x):
    """NaN -> null, so the JSON stays strict."""
    if isinstance(x, dict):
        return {k: strict(v) for k, v in x.items()}
    if isinstance(x, list):
        return [strict(v) for v in x]
    return None if isinstance(x, float) and math.isnan(x) else x


def knob_of(row):
    """The one knob this point moves away from the defaults (None for the base point)."""
    if row.get("integrator", "") not in ("", DEFAULTS["integrator"]) or adaptive(row):
        return "integrator"
    for k in ("dt_factor", "Delta", "N", "strain", "seed"):
        v = row.get(k, "")
        if v != "" and not math.isclose(number(v), DEFAULTS[k], rel_tol=1e-9):
            return k
    return None


def adaptive(row):
    return str(row.get("adaptive_dt", "")).lower() in ("true", "1")


def per_step(row):
    """An adaptive run counts steps of dt, not the substeps inside them."""
    return " (steps of dt)" if adaptive(row) else ""


def stiffness(row):
    """', Delta X' where an integrator's point also moves the stiffness (the implicit Delta row)."""
    v = row.get("Delta", "")
    if v == "" or math.isclose(number(v), DEFAULTS["Delta"], rel_tol=1e-9):
        return ""
    return f", Delta {v}"


def setting(row, knob):
    if knob == "integrator":
        return integrator_setting(row) + stiffness(row)
    v = row.get(knob, "")
    return v if v != "" else str(DEFAULTS[knob])


def integrator_setting(row):
    kind = row.get("integrator", "") or DEFAULTS["integrator"]
    if kind == "inertial":
        return f"inertial, rho = {row.get('density', '?')}"
    name = {"overdamped_explicit": "explicit", "overdamped_implicit": "implicit"}.get(kind, kind)
    if not adaptive(row):
        return DEFAULTS["integrator"] if kind == DEFAULTS["integrator"] else \
            f"{name}, dt_factor {row.get('dt_factor', '') or DEFAULTS['dt_factor']}"
    bound = (f"displacement {row.get('adaptive_displacement', '') or 0.5}"
             if kind == "overdamped_implicit" else
             f"dt lambda_max <= {row.get('adaptive_stability', '') or 1}")
    return f"{name} adaptive, dt_factor {row.get('dt_factor', '')} the longest, {bound}"


def explicit_at_stiffness(row, base, delta_points):
    """The integrator's reference: the default explicit step at the row's Delta."""
    if not stiffness(row):
        return base
    match = [r for r in delta_points if math.isclose(number(r["Delta"]), number(row["Delta"]), rel_tol=1e-9)]
    if not match:
        sys.exit(f"accuracy_map: {setting(row, 'integrator')} needs the explicit point at its Delta")
    return match[0]


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    table = os.path.join(argv[1], "sweep.csv")
    if not os.path.exists(table):
        sys.exit(f"accuracy_map: no {table} (run the sweep first)")
    out = argv[2]
    os.makedirs(out, exist_ok=True)
    rows = [r for r in csv.DictReader(open(table)) if r["status"] == "done"]
    base = [r for r in rows if knob_of(r) is None]
    if len(base) != 1:
        sys.exit(f"accuracy_map: expected one point at the defaults, found {len(base)}")
    base = base[0]
    knobs = {}
    for r in rows:
        k = knob_of(r)
        if k is not None:
            knobs.setdefault(k, [base]).append(r)

    def value(r, key):
        return number(r[key]), number(r.get(key + "_err"))

    result = {}
    lines = ["| knob | setting | steady | mu | phi | L | chi | d mu / sigma | d phi / sigma | wall s | particle-steps/s |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for knob in ("seed", "dt_factor", "Delta", "N", "strain", "integrator"):
        group = knobs.get(knob)
        if not group:
            continue
        if knob == "seed":
            ref = base
        elif knob == "integrator":
            ref = None  # per point: the explicit step at the point's stiffness (below)
        else:
            pick = FINEST[knob]
            target = pick(number(setting(r, knob)) for r in group)
            ref = next(r for r in group if number(setting(r, knob)) == target)
        group.sort(key=lambda r: (r is not base) if knob == "integrator" else number(setting(r, knob)))
        result[knob] = []
        for r in group:
            if knob == "integrator":
                ref = explicit_at_stiffness(r, base, knobs.get("Delta", []))
            entry = {"setting": setting(r, knob), "steady": r["steady"], "reference": r is ref,
                     "wall_seconds": number(r["wall_seconds"]),
                     "particle_steps_per_s": number(r["particle_steps"]) / number(r["wall_seconds"])}
            for o in OBSERVABLES:
                v, e = value(r, o)
                rv, re = value(ref, o)
                entry[o] = {"mean": v, "error": e, "deviation": v - rv,
                            "sigma": math.hypot(e, re) if r is not ref else e}
            result[knob].append(entry)

            def cell(o, digits):
                x = entry[o]
                return f"{x['mean']:.{digits}f} ± {x['error']:.{digits}f}"

            def dev(o):
                x = entry[o]
                if entry["reference"]:
                    return "reference"
                return f"{x['deviation'] / x['sigma']:+.1f}" if x["sigma"] > 0 else "-"

            lines.append(f"| {knob} | {entry['setting']} | {entry['steady']} | {cell('mu', 3)} | {cell('phi', 4)} | "
                         f"{cell('L', 2)} | {cell('chi', 3)} | {dev('mu')} | {dev('phi')} | "
                         f"{entry['wall_seconds']:.0f} | {entry['particle_steps_per_s']:.3g}{per_step(r)} |")
    open(os.path.join(out, "accuracy.md"), "w").write("\n".join(lines) + "\n")
    json.dump(strict(result), open(os.path.join(out, "accuracy.json"), "w"), indent=1, allow_nan=False)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for ax, o, label in ((axes[0], "mu", r"$\mu - \mu_{ref}$"), (axes[1], "phi", r"$\phi - \phi_{ref}$")):
        seeds = [e[o]["mean"] for e in result.get("seed", [])]
        if len(seeds) >= 2:  # the scatter of independent runs: what no knob can beat
            spread = float(np.std(seeds, ddof=1))
            ax.axhspan(-spread, spread, color="grey", alpha=0.2, label=f"seed scatter (1 s.d., {len(seeds)} runs)")
        for knob, entries in result.items():
            pts = [e for e in entries if not e["reference"]]
            if not pts or knob == "seed":
                continue
            ax.errorbar([e["wall_seconds"] for e in pts], [e[o]["deviation"] for e in pts],
                        yerr=[e[o]["sigma"] for e in pts], marker="o", capsize=3, label=knob)
            for e in pts:
                tag = e["setting"].split(",")[0] + "".join(
                    ", " + part.strip() for part in e["setting"].split(",")[1:] if "Delta" in part)
                ax.annotate(tag, (e["wall_seconds"], e[o]["deviation"]),
                            fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.axhline(0, color="k", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("wall time of the point, s (one thread)")
        ax.set_ylabel(label + " against each knob's finest setting")
        ax.legend(fontsize=8)
    b = base
    fig.suptitle(f"Accuracy against cost: mu_p = {b['mu_p']}, J = {b['J_set']}, N = {b['N']} "
                 "(one knob at a time from the defaults)", fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "accuracy.png"), dpi=130)
    print(f"accuracy_map: {out}/accuracy.md, accuracy.json, accuracy.png ({len(rows)} points)")


if __name__ == "__main__":
    main(sys.argv)
