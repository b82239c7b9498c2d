#!/usr/bin/env bash
# Preparation cost against system size: the steps the default start (wall strips sedimented,
# disks placed and their overlaps relaxed) takes before the first shear step, for N from 400
# to 50,000, read from each run's summary.json. The study's sedimentation (preparation =
# sediment) is shown beside it up to the N it can afford (its steps grow like the gap squared).
# Usage: bash bench/preparation_steps.sh [BUILD_DIR] [MAX_SEDIMENT_N]    (docs/benchmarks.md)
set -euo pipefail
build=${1:-build}
max_sediment=${2:-4000}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf "%8s %12s %22s %22s\n" N preparation "prep steps (direct)" "prep steps (sediment)"
for n in 400 1000 4000 16000 50000; do
  "$build"/shearlab run presets/demo.json --set N=$n --set strain=0.1 --set sample_every=0.05 \
    --set transient_block=0.05 --set error_block=0.05 --out "$out/d$n" --force --quiet > /dev/null
  direct=$(python3 -c "import json;print(json.load(open('$out/d$n/summary.json'))['cost']['preparation_steps'])")
  sediment="-"
  if [ "$n" -le "$max_sediment" ]; then
    "$build"/shearlab run presets/demo.json --set N=$n --set strain=0.1 --set sample_every=0.05 \
      --set transient_block=0.05 --set error_block=0.05 --set preparation=sediment \
      --out "$out/s$n" --force --quiet > /dev/null
    sediment=$(python3 -c "import json;print(json.load(open('$out/s$n/summary.json'))['cost']['preparation_steps'])")
  fi
  printf "%8s %12s %22s %22s\n" "$n" direct "$direct" "$sediment"
done
