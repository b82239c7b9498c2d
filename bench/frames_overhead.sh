#!/usr/bin/env bash
# What `run --frames` costs a headless run: the same preset run with and without PNG frames
# (every 0.1 strain by default, 1024x1024, colour mode contacts), alternating the two so both
# see the same machine (it is shared and noisy). Prints each wall time, the median of each and
# the median of the per-repetition ratios (frames / no frames).
#   bash bench/frames_overhead.sh [PRESET] [REPS] [EVERY] [SIZE]
#   defaults: presets/demo.json 3 0.1 1024x1024
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-presets/demo.json}
reps=${2:-3}
every=${3:-0.1}
size=${4:-1024x1024}
bin=build/shearlab
[ -x "$bin" ] || { echo "build first: bash tools/bootstrap.sh build" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
wall() {  # ARGS... -> wall seconds of one run
  local t0 t1
  t0=$(date +%s.%N)
  "$bin" run "$preset" --out "$work/run" --force --quiet "$@" > /dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f", b - a}'
}

printf "%-5s %-12s %-12s %-8s %s\n" rep "plain s" "frames s" ratio frames
plain=() framed=() ratios=()
for r in $(seq "$reps"); do
  p=$(wall)
  f=$(wall --frames --frames-every "$every" --size "$size")
  n=$(ls "$work/run/frames" | grep -c '^frame_.*\.png$')
  q=$(awk -v a="$f" -v b="$p" 'BEGIN {printf "%.3f", a / b}')
  plain+=("$p") framed+=("$f") ratios+=("$q")
  printf "%-5s %-12s %-12s %-8s %s\n" "$r" "$p" "$f" "$q" "$n"
done
printf "median %-12s %-12s %-8s (%s, frames every %s strain at %s)\n" \
  "$(printf '%s\n' "${plain[@]}" | median)" "$(printf '%s\n' "${framed[@]}" | median)" \
  "$(printf '%s\n' "${ratios[@]}" | median)" "$preset" "$every" "$size"
