#!/usr/bin/env bash
# Walls against bulk (issue 13 part 3): the same (mu_p, J) points sheared between rough walls
# and in a Lees-Edwards box at constant pressure, N disks each. Prints the steady means of mu
# and phi (bulk slab for walls, the whole box for LE) with block error bars, their difference
# in combined sigmas, and whether the wall run's velocity profile (profiles.json) is banded:
# the local shear rate from linear fits over the lower, middle and upper third of the bulk
# slab, banded when the largest and smallest differ by more than a factor 2. Also the walls'
# bulk-slab contact shear stress (profiles.json), the quantity the Lees-Edwards virial matches.
# Usage: bash bench/walls_vs_bulk.sh [BIN] [N] [STRAIN] [POINTS] [THREADS]
#   POINTS: "mu_p:J ..." (default "0.5:0.01 0.5:0.05 0.1:0.01")
set -euo pipefail
bin=${1:-build-le/shearlab}
N=${2:-1000}
strain=${3:-20}
points=${4:-"0.5:0.01 0.5:0.05 0.1:0.01"}
threads=${5:-1}
out=${OUT:-$(mktemp -d)}
echo "N = $N, strain $strain, runs in $out"
printf "%-6s %-6s | %-17s %-17s %-6s | %-17s %-17s %-6s | %s\n" mu_p J "mu walls" "mu LE" \
  "d/sig" "phi walls" "phi LE" "d/sig" "wall profile: local rate / gamma_dot (low mid high)"
for point in $points; do
  mu=${point%%:*}
  J=${point##*:}
  for b in walls lees_edwards; do
    dir="$out/${b}_mu${mu}_J${J}"
    [ -f "$dir/summary.json" ] && continue
    "$bin" run presets/demo.json --set N="$N" --set mu_p="$mu" --set J="$J" \
      --set strain="$strain" --set boundary="$b" --threads "$threads" --out "$dir" --force \
      --quiet > "$dir.log" 2>&1 || { echo "run failed: $dir.log"; tail -3 "$dir.log"; }
  done
  python3 - "$out/walls_mu${mu}_J${J}" "$out/lees_edwards_mu${mu}_J${J}" "$mu" "$J" <<'PY'
import json, sys, math
walls, le, mu, J = sys.argv[1:5]
w = json.load(open(walls + "/summary.json"))
b = json.load(open(le + "/summary.json"))
def cell(s, k):
    return "%.4f +- %.4f" % (s[k]["mean"], s[k]["error"] or float("nan"))
def sig(k):
    d = b[k]["mean"] - w[k]["mean"]
    e = math.hypot(w[k]["error"] or float("nan"), b[k]["error"] or float("nan"))
    return "%+.1f" % (d / e)
prof = json.load(open(walls + "/profiles.json"))
p = prof.get("steady", prof) if isinstance(prof, dict) else prof
y, vx = p["y"], p["vx"]
gd = float(J)
m = float(json.load(open(walls + "/summary.json"))["parameters"]["bulk_margin"])
lo, hi = min(y) + m, max(y) - m
pts = [(yy, v) for yy, v in zip(y, vx) if lo <= yy <= hi and v is not None]
def slope(seg):
    n = len(seg)
    if n < 2: return float("nan")
    my = sum(a for a, _ in seg) / n; mv = sum(c for _, c in seg) / n
    return sum((a - my) * (c - mv) for a, c in seg) / sum((a - my) ** 2 for a, _ in seg)
t = len(pts) // 3
rates = [slope(pts[:t]) / gd, slope(pts[t:2 * t]) / gd, slope(pts[2 * t:]) / gd]
ok = [r for r in rates if r == r]
banded = len(ok) == 3 and (min(ok) <= 0 or max(ok) / min(ok) > 2)
print("%-6s %-6s | %-17s %-17s %-6s | %-17s %-17s %-6s | %.2f %.2f %.2f %s" % (
    mu, J, cell(w, "mu"), cell(b, "mu"), sig("mu"), cell(w, "phi"), cell(b, "phi"), sig("phi"),
    rates[0], rates[1], rates[2], "BANDED" if banded else "no banding"))
# The walls' bulk: contact shear stress of the planes in the bulk slab (profiles.json sigma_xy,
# the drag of the layers above each plane apart), over the walls' p.
sx = [v for yy, v in zip(y, p["sigma_xy"]) if lo <= yy <= hi and v is not None]
mu_bulk = sum(sx) / len(sx) / w["p"]["mean"]
print("       walls: bulk-slab contact stress / p = %.4f (LE mu %.4f, %+.1f%%); wall mu - that = %.4f"
      " is the drag of the slipping wall layers" % (mu_bulk, b["mu"]["mean"],
      100 * (b["mu"]["mean"] / mu_bulk - 1), w["mu"]["mean"] - mu_bulk))
print("       steady: walls %s from strain %.1f, LE %s from strain %.1f; H walls %.1f, LE %.1f" % (
    w["steady_state"]["reached"], w["steady_state"]["start_strain"],
    b["steady_state"]["reached"], b["steady_state"]["start_strain"], w["H"]["mean"], b["H"]["mean"]))
PY
done
