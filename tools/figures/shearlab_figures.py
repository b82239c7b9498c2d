#!/usr/bin/python3
"""shearlab figures DIR [--out OUTDIR]: every figure of a sweep (DIR/sweep.csv from `shearlab
sweep`) as PNGs in OUTDIR (default DIR/figures), and OUTDIR/fits.json with the fitted numbers.

Exit codes: 0 every figure drawn or skipped with a note; 1 a figure failed (the others are
still drawn); 2 bad input (no DIR, no sweep.csv, a missing Python module)."""
import argparse
import json
import math
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # the sibling modules
sys.dont_write_bytecode = True  # no __pycache__ in the source tree or an installed prefix


def finite_or_null(value):
    """fits.json is strict JSON: a NaN or infinity a fit may leave becomes null."""
    if isinstance(value, dict):
        return {k: finite_or_null(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_or_null(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def fail(message, code=2):
    print(f"shearlab figures: {message}", file=sys.stderr)
    sys.exit(code)


def modules():
    missing = []
    for name, package in (("numpy", "python3-numpy"), ("matplotlib", "python3-matplotlib"),
                          ("pandas", "python3-pandas")):
        try:
            __import__(name)
        except ImportError:
            missing.append((name, package))
    if missing:
        fail(f"{sys.executable} cannot import {', '.join(n for n, _ in missing)}: install "
             f"Debian's {' '.join(p for _, p in missing)} (apt-get install), or point "
             "SHEARLAB_PYTHON at a python3 that has them")


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog="shearlab figures",
        description="The figures of a sweep (DIR/sweep.csv) as PNGs, and fits.json with the "
                    "fitted numbers (J_c, phi_c, exponents).")
    ap.add_argument("dir", metavar="DIR", help="a folder written by shearlab sweep")
    ap.add_argument("--out", "-o", metavar="OUTDIR", help="where to write (default DIR/figures)")
    a = ap.parse_args(argv)
    # Input first (stdlib only): a wrong folder is answered before the slow imports.
    if not os.path.isdir(a.dir):
        fail(f"'{a.dir}' is not a folder (expected a sweep's output folder holding sweep.csv, "
             "written by `shearlab sweep SWEEP.json --out DIR`)")
    if not os.path.isfile(os.path.join(a.dir, "sweep.csv")):
        fail(f"'{a.dir}' holds no sweep.csv (written by `shearlab sweep SWEEP.json --out DIR`)")
    modules()
    import sweep_figures as sf
    from sweep_fits import sweep_fits
    from sweep_table import SweepTableError, finished, read_sweep, with_regimes

    try:
        table = read_sweep(a.dir)
    except SweepTableError as e:
        fail(str(e))
    out = a.out or os.path.join(a.dir, "figures")
    os.makedirs(out, exist_ok=True)
    points = with_regimes(finished(table))
    steady = points[points["steady"]]
    notes = []
    if len(points) < len(table):
        notes.append(f"{len(table) - len(points)} of {len(table)} points not done (failed or "
                     "pending): left out")
    if len(steady) < len(points):
        notes.append(f"{len(points) - len(steady)} done points not steady: drawn hollow, not "
                     "fitted")
    fits = sweep_fits(steady) if len(steady) else {"per_mu_p": {}, "J_c": {}, "phi_c": {},
                                                      "J_c_scaling": None}
    for m, j in fits["J_c"].items():
        if j is None and float(m) > 0:
            notes.append(f"mu_p = {m}: no J_c (D_cont / D_visc does not cross 1 between its "
                         "steady points, or is missing)")
    failed = 0
    if len(points) == 0:
        notes.append("no finished point: no figure")
    else:
        sweep = sf.Sweep(points, fits)
        for name, draw in sf.FIGURES:
            path = os.path.join(out, name)
            try:
                draw(sweep, path)
                print(f"shearlab figures: wrote {path}")
            except sf.Skip as why:
                notes.append(f"{name} skipped: {why}")
            except Exception:  # one broken figure must not cost the others
                failed += 1
                print(f"shearlab figures: {name} failed:\n{traceback.format_exc()}",
                      file=sys.stderr)
    for n in notes:
        print(f"shearlab figures: note: {n}")
    record = {
        "sweep": os.path.join(a.dir, "sweep.csv"),
        "points": {"rows": int(len(table)), "done": int(len(points)), "fitted": int(len(steady))},
        "method": {
            "J_c": "largest J where D_cont/D_visc crosses 1, linear in (log J, log ratio) "
                   "between the bracketing steady points of one mu_p",
            "phi_c": "phi = phi_c - a J^gamma_phi, least squares weighted by phi_err "
                     "(variable projection over gamma_phi)",
            "exponents": "log-log least squares weighted by the *_err columns; groups "
                         "'viscous' (Frictionless, Rolling) and 'sliding' (D_cont > D_visc)",
        },
        **fits,
        "notes": notes,
    }
    with open(os.path.join(out, "fits.json"), "w") as f:
        json.dump(finite_or_null(record), f, indent=1, allow_nan=False, default=float)
    print(f"shearlab figures: wrote {os.path.join(out, 'fits.json')}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
