#!/usr/bin/env bash
# Time to steady state of the demo at J = 0.05 and 0.01 over several seeds: the first strain at
# which the run, cut there, has a window passing the state-point criterion (shearlab analyse
# --time-to-steady), and the median over the seeds (one seed's answer scatters by a few strains
# at 400 disks). RUN_BIN runs the scenes (e.g. an older build, for a before/after table);
# ANALYSE_BIN judges them (the current build).
# EXTRA: further --set options for every run (e.g. the 2 D walls an older build's demo set).
# Usage: [EXTRA=...] bash bench/time_to_steady.sh [RUN_BIN] [ANALYSE_BIN] [SEEDS] [STRAIN]
set -euo pipefail
run_bin=${1:-build/shearlab}
analyse_bin=${2:-build/shearlab}
seeds=${3:-"1 2 3 4 5"}
strain=${4:-30}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for J in 0.05 0.01; do
  times=()
  for seed in $seeds; do
    # shellcheck disable=SC2086
    "$run_bin" run presets/demo.json ${EXTRA:-} --set J=$J --set seed=$seed --set strain=$strain \
      --out "$out/J${J}_$seed" --force --quiet > /dev/null 2>&1 || true
    t=$("$analyse_bin" analyse "$out/J${J}_$seed" --time-to-steady |
      awk '/time to steady/ { if ($0 ~ /not met/) print "inf"; else print $NF }')
    times+=("$t")
  done
  median=$(printf "%s\n" "${times[@]}" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  echo "J = $J: time to steady per seed: ${times[*]}; median $median (cut at $strain strains)"
done
