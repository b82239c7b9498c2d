#!/usr/bin/env bash
# The table of modules in docs/benchmarks.md: instructions per particle-step (callgrind, the same
# under any load) of the sheared 1,000-disk state with one module switched on at a time, and the
# cost of one sample and of one pebble-game analysis in particle-steps of the base step.
# Usage: bash bench/module_costs.sh [BUILD_DIR] [STEPS]
set -euo pipefail
build=${1:-build}
steps=${2:-256}
bin="$build/bench/shearlab_modules"
export SHEARLAB_BENCH_CACHE=${SHEARLAB_BENCH_CACHE:-/tmp/shearlab-bench-cache}
mkdir -p "$SHEARLAB_BENCH_CACHE"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" base 1 > /dev/null  # prepares and caches the walls' state (the bulk one is prepared each time, outside the counts)
for m in base frictionless lees_edwards inertial samples rigidity; do
  valgrind --tool=callgrind --callgrind-out-file="$work/$m.out" \
    --toggle-collect='*measuredRun*' "$bin" "$m" "$steps" > "$work/$m.txt" 2> "$work/$m.err"
  grep -o 'Collected : [0-9]*' "$work/$m.err" | awk '{print $3}' > "$work/$m.ir"
done
/usr/bin/python3 - "$work" <<'PY'
import sys
work = sys.argv[1]
def run(m):
    f = open(f"{work}/{m}.txt").read().split()
    kv = dict(zip(f[0::2], f[1::2]))
    return int(open(f"{work}/{m}.ir").read()), kv
base_ir, base = run("base")
per_ps = base_ir / float(base["particle-steps"])
grains = int(base["grains"])
print(f"| module | instructions per particle-step | against the base |")
print(f"|---|---|---|")
for m, what in [("base", "friction, walls, overdamped (no sample)"),
                ("frictionless", "friction off (mu_p = 0: no tangential springs, torques or rotation)"),
                ("lees_edwards", "Lees-Edwards box instead of walls"),
                ("inertial", "inertial integrator (rho = 1000, e = 0.7)")]:
    ir, kv = run(m)
    x = ir / float(kv["particle-steps"])
    print(f"| {what} | {x:.0f} | {x / per_ps:.2f} |")
s_ir, s = run("samples")
r_ir, r = run("rigidity")
sample = (s_ir - base_ir) / int(s["samples"]) / (per_ps * grains)
rigid = (r_ir - s_ir) / int(r["rigidity"]) / (per_ps * grains)
print()
print(f"one sample (observables and gap profile): {sample:.1f} steps of the base step")
print(f"one pebble-game analysis: {rigid:.1f} steps of the base step")
print(f"(base: {per_ps:.0f} instructions per particle-step, {grains} grains, {base['steps']} steps counted)")
PY
