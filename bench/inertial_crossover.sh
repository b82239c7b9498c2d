#!/usr/bin/env bash
# The viscous-to-inertial crossover at fixed mu_p and J: the disk density rho sets
# I / (C_d J) = sqrt(rho p) D / (C_d eta0) (independent of J), so a sweep over rho at one J is a
# sweep over St = I^2 / J. For each point: steady-state mu, phi, L, chi, L_T, I, St, Dt_visc,
# Dt_cont, Dt_coll from summary.json, and the study's estimate
#   mu_est = (C_d J + I) L^2 + 2 mu_p chi L_T,   C_d = 28 c_d phi_c / (3 pi)
# against the measured mu (phi_c = 0.80 assumed for C_d; the estimate is a scaling form, so the
# ratio mu_est / mu is what to compare across the crossover, not its value).
# Usage: bash bench/inertial_crossover.sh [BIN] [N] [STRAIN] [J] [MU_P] [DENSITIES]
set -euo pipefail
bin=${1:-build/shearlab}
N=${2:-400}
strain=${3:-8}
J=${4:-0.002}
mu=${5:-0.5}
densities=${6:-"1e2 1e3 1e4 1e5"}
out=${OUT:-$(mktemp -d)}
echo "# N=$N J=$J mu_p=$mu strain=$strain restitution=0.7 (runs in $out)"
printf "%-8s %-8s %-8s %-9s %-7s %-7s %-7s %-7s %-7s %-7s %-8s %-8s %-8s %-7s %-7s %-6s\n" \
  rho "I/CdJ" St mu mu_err phi L chi L_T I Dt_visc Dt_cont Dt_coll mu_est ratio sec
for rho in $densities; do
  dir="$out/rho_$rho"
  start=$(date +%s)
  if [ -z "${REUSE:-}" ] || [ ! -f "$dir/summary.json" ]; then  # REUSE=1: keep finished runs
    "$bin" run presets/inertial-demo.json --set N="$N" --set J="$J" --set mu_p="$mu" \
      --set density="$rho" --set strain="$strain" --set restitution=0.7 \
      --out "$dir" --force --quiet > /dev/null
  fi
  secs=$(( $(date +%s) - start ))
  python3 - "$dir/summary.json" "$rho" "$J" "$mu" "$secs" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
rho, J, mu_p, secs = float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
v = s  # each observable at the top level: {"mean": ..., "error": ...}
def m(k, part="mean"):
    x = v.get(k)
    return x[part] if isinstance(x, dict) and x[part] is not None else float("nan")
c_d = 3 * math.pi / (1 - 0.76)
C_d = 28 * c_d * 0.80 / (3 * math.pi)
Jm, I = m("J"), m("I")
est = (C_d * Jm + I) * m("L") ** 2 + 2 * mu_p * m("chi") * m("L_T")
print(f"{rho:<8.0e} {math.sqrt(rho) / C_d:<8.3f} {m('St'):<8.3g} {m('mu'):<9.4f} "
      f"{m('mu', 'error'):<7.4f} {m('phi'):<7.4f} {m('L'):<7.3g} {m('chi'):<7.3f} "
      f"{m('L_T'):<7.3g} {I:<7.3g} {m('Dt_visc'):<8.4f} {m('Dt_cont'):<8.4f} "
      f"{m('Dt_coll'):<8.4f} {est:<7.3f} {est / m('mu'):<7.3f} {secs:<6} "
      f"steady={s['steady_state'].get('reached')} residual={s['energy_residual']:.3g}")
PY
done
