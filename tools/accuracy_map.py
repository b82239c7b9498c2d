#!/usr/bin/python3
"""The accuracy-vs-cost map from a sweep that moves one knob at a time away from the defaults
(presets/sweep-accuracy-quick.json): for each knob, every setting's steady-state mu, phi, L and
chi with their errors, the deviation from the knob's finest setting (dt_factor and Delta: the
smallest; N and the window: the largest; an integrator: the default explicit step at the
point's Delta, seed by seed where both ran at several seeds), and the cost
(wall time, particle-steps per second). Each deviation is divided by two yardsticks: the combined
block errors of the two means ("/ sigma"), and the scatter of a difference of two independent
runs, sqrt 2 times the seed points' sample s.d. ("/ seeds"; needs the base point and at least
two other seeds). Writes OUT/accuracy.md (the table), OUT/accuracy.json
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


def explicit_at_stiffness(row, base, delta_points, seed_points):
    """The integrator's reference: the default explicit step at the row's Delta, every seed the
    sweep ran it at (the base and seed points at the default Delta), so that a setting run at
    several seeds is compared seed by seed."""
    if not stiffness(row):
        return runs_at_defaults(base, seed_points)
    match = [r for r in delta_points if r is not base and
             math.isclose(number(r["Delta"]), number(row["Delta"]), rel_tol=1e-9)]
    if not match:
        sys.exit(f"accuracy_map: {setting(row, 'integrator')} needs the explicit point at its Delta")
    return match


def runs_at_defaults(base, seed_points):
    """The base point and the seed points (which hold the base once the sweep has any)."""
    return [base] + [r for r in seed_points if r is not base]


def seed_scatter(base, seed_points):
    """Sample s.d. of the seed runs' means (the base point's among them) per observable: how far
    independent runs of one scene scatter, which the block errors of one window understate
    where the run wanders more slowly than a block. 0 with fewer than three runs."""
    runs = runs_at_defaults(base, seed_points)
    out = {"runs": len(runs)}
    for o in OBSERVABLES:
        means = [number(r[o]) for r in runs]
        finite = len(runs) >= 3 and all(math.isfinite(m) for m in means)
        out[o] = float(np.std(means, ddof=1)) if finite else 0.0
    return out


def seed_of(row):
    v = row.get("seed", "")
    return int(number(v)) if v != "" else DEFAULTS["seed"]


def settings_of(knob, group, base, seed_points, inputs):
    """A knob's settings in order, each as its runs: one run, or where the sweep ran a setting at
    several seeds all of them, the default setting then with the seed points of those seeds.
    An integrator's setting is every input column but the seed (its label leaves some out)."""
    if knob == "seed":
        return [[r] for r in sorted(group, key=lambda r: number(setting(r, knob)))]
    if knob == "integrator":  # the base first, then each setting with all its seeds
        by_setting = {}
        for r in group:
            by_setting.setdefault(tuple(r.get(c, "") for c in inputs), []).append(r)
        for runs in by_setting.values():
            seeds = [seed_of(r) for r in runs]
            if len(set(seeds)) != len(seeds):
                sys.exit(f"accuracy_map: {setting(runs[0], knob)} ran twice at one seed ({sorted(seeds)})")
        seeded = {seed_of(r) for runs in by_setting.values() if len(runs) > 1 for r in runs}
        ordered = sorted(by_setting.values(), key=lambda runs: not any(x is base for x in runs))
        ordered[0] += [r for r in seed_points if seed_of(r) in seeded and r is not base]
        return [sorted(runs, key=seed_of) for runs in ordered]
    by_setting = {}
    for r in group:
        by_setting.setdefault(number(setting(r, knob)), []).append(r)
    seeded = {seed_of(r) for runs in by_setting.values() if len(runs) > 1 for r in runs}
    default = number(setting(base, knob))
    by_setting[default] += [r for r in seed_points if seed_of(r) in seeded and r not in by_setting[default]]
    return [sorted(by_setting[k], key=seed_of) for k in sorted(by_setting)]


def steadiness(runs):
    if len(runs) == 1:
        return runs[0]["steady"]
    return f"{sum(r['steady'] == 'true' for r in runs)} of {len(runs)}"


def compare(runs, refs, o, scatter, is_ref):
    """Mean, error and deviation from the reference of observable o. One run: its block error,
    the deviation from the reference's run at the same seed (else its first). Several seeds:
    the seed mean with its standard error, the deviation the mean of the differences seed by
    seed, with their standard error as both yardsticks."""
    value = {seed_of(r): (number(r[o]), number(r.get(o + "_err"))) for r in runs}
    ref_value = {seed_of(r): (number(r[o]), number(r.get(o + "_err"))) for r in refs}
    if len(runs) == 1:
        (seed, (v, e)), = value.items()
        rv, re = ref_value.get(seed, next(iter(ref_value.values())))
        return {"mean": v, "error": e, "deviation": v - rv,
                "sigma": e if is_ref else math.hypot(e, re),
                "seed_sigma": scatter[o] if is_ref else math.sqrt(2) * scatter[o]}
    means = [v for v, _ in value.values()]
    mean, error = float(np.mean(means)), float(np.std(means, ddof=1) / math.sqrt(len(means)))
    if is_ref:
        return {"mean": mean, "error": error, "deviation": 0.0, "sigma": error, "seed_sigma": error}
    common = sorted(set(value) & set(ref_value))
    diffs = [value[k][0] - ref_value[k][0] for k in common]
    if len(diffs) < 2:  # not one seed's difference shown as the several seeds' deviation
        return {"mean": mean, "error": error, "deviation": math.nan, "sigma": math.nan,
                "seed_sigma": math.nan}
    spread = float(np.std(diffs, ddof=1) / math.sqrt(len(diffs)))
    return {"mean": mean, "error": error, "deviation": float(np.mean(diffs)),
            "sigma": spread, "seed_sigma": spread}


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    table = os.path.join(argv[1], "sweep.csv")
    if not os.path.exists(table):
        sys.exit(f"accuracy_map: no {table} (run the sweep first)")
    out = argv[2]
    os.makedirs(out, exist_ok=True)
    reader = csv.DictReader(open(table))
    rows = [r for r in reader if r["status"] == "done"]
    # The sweep's own columns (after "diagnosis") and the point's size and length: its inputs.
    columns = reader.fieldnames
    inputs = [c for c in columns[columns.index("diagnosis") + 1:] if c != "seed"] + ["N", "strain"]
    base = [r for r in rows if knob_of(r) is None]
    if len(base) != 1:
        sys.exit(f"accuracy_map: expected one point at the defaults, found {len(base)}")
    base = base[0]
    knobs = {}
    for r in rows:
        k = knob_of(r)
        if k is not None:
            knobs.setdefault(k, [base]).append(r)

    result = {}
    scatter = seed_scatter(base, knobs.get("seed", []))
    lines = ["| knob | setting | steady | mu | phi | L | chi | d mu / sigma | d phi / sigma | "
             "d mu / seeds | d phi / seeds | wall s | particle-steps/s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for knob in ("seed", "dt_factor", "Delta", "N", "strain", "integrator"):
        group = knobs.get(knob)
        if not group:
            continue
        if knob in ("seed", "integrator"):
            ref = base  # an integrator's point: against the explicit step at its stiffness (below)
        else:
            pick = FINEST[knob]
            target = pick(number(setting(r, knob)) for r in group)
            ref = next(r for r in group if number(setting(r, knob)) == target)
        result[knob] = []
        settings = settings_of(knob, group, base, knobs.get("seed", []), inputs)
        for runs in settings:
            r = runs[0]
            if knob == "integrator":
                refs = explicit_at_stiffness(r, base, knobs.get("Delta", []), knobs.get("seed", []))
            else:
                # The runs of the reference's setting, all its seeds (one run for the seed knob).
                refs = next((s for s in settings if any(x is ref for x in s)), [ref])
            is_ref = any(x is ref for x in runs)
            shared = {seed_of(x) for x in runs} & {seed_of(x) for x in refs}
            if len(runs) > 1 and not is_ref and len(shared) < 2:
                print(f"accuracy_map: {knob} {setting(r, knob)} shares {len(shared)} seed(s) with its "
                      "reference; its deviation is left blank", file=sys.stderr)
            walls = [number(x["wall_seconds"]) for x in runs]
            entry = {"setting": setting(r, knob), "steady": steadiness(runs), "reference": is_ref,
                     "seeds": [seed_of(x) for x in runs],
                     "wall_seconds": sum(walls) / len(walls),
                     "particle_steps_per_s": sum(number(x["particle_steps"]) for x in runs) / sum(walls)}
            for o in OBSERVABLES:
                entry[o] = compare(runs, refs, o, scatter, is_ref)
            result[knob].append(entry)
            shown = entry["setting"] + (f" (seeds {', '.join(map(str, entry['seeds']))})" if len(runs) > 1 else "")

            def cell(o, digits):
                x = entry[o]
                return f"{x['mean']:.{digits}f} ± {x['error']:.{digits}f}"

            def dev(o, yardstick="sigma"):
                x = entry[o]
                if entry["reference"]:
                    return "reference"
                return f"{x['deviation'] / x[yardstick]:+.1f}" if x[yardstick] > 0 else "-"

            lines.append(f"| {knob} | {shown} | {entry['steady']} | {cell('mu', 3)} | {cell('phi', 4)} | "
                         f"{cell('L', 2)} | {cell('chi', 3)} | {dev('mu')} | {dev('phi')} | "
                         f"{dev('mu', 'seed_sigma')} | {dev('phi', 'seed_sigma')} | "
                         f"{entry['wall_seconds']:.0f} | {entry['particle_steps_per_s']:.3g}{per_step(r)} |")
    if any(scatter[o] > 0 for o in OBSERVABLES):
        lines.append("")
        lines.append(f"Seed scatter (sample s.d. of the {scatter['runs']} seed runs' means; a '/ seeds' "
                     "column divides a one-seed row's deviation by sqrt 2 times it, the scatter of a difference of two "
                     "runs, and a row at several seeds by its paired standard error): " +
                     ", ".join(f"{o} {scatter[o]:.3g}" for o in OBSERVABLES) + ".")
    open(os.path.join(out, "accuracy.md"), "w").write("\n".join(lines) + "\n")
    result["seed_scatter"] = scatter
    json.dump(strict(result), open(os.path.join(out, "accuracy.json"), "w"), indent=1, allow_nan=False)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for ax, o, label in ((axes[0], "mu", r"$\mu - \mu_{ref}$"), (axes[1], "phi", r"$\phi - \phi_{ref}$")):
        seeds = [e[o]["mean"] for e in result.get("seed", [])]
        if len(seeds) >= 2:  # the scatter of independent runs: what no knob can beat
            spread = float(np.std(seeds, ddof=1))
            ax.axhspan(-spread, spread, color="grey", alpha=0.2, label=f"seed scatter (1 s.d., {len(seeds)} runs)")
        for knob, entries in result.items():
            if knob == "seed_scatter":
                continue
            pts = [e for e in entries if not e["reference"]]
            if not pts or knob == "seed":
                continue
            ax.errorbar([e["wall_seconds"] for e in pts], [e[o]["deviation"] for e in pts],
                        yerr=[e[o]["sigma"] if math.isfinite(e[o]["sigma"]) else 0.0 for e in pts], marker="o", capsize=3, label=knob)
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
