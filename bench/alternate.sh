#!/usr/bin/env bash
# Two (or more) builds of shearlab_bench timed in turn, so that the host's drift falls on all of
# them alike: ROUNDS rounds, each running every binary once on FILTER. Prints, per benchmark,
# each binary's median time and every round's, and the ratio of each binary's median to the
# first binary's (the baseline).
#   bash bench/alternate.sh FILTER ROUNDS BASELINE_BENCH OTHER_BENCH...
# e.g. bash bench/alternate.sh 'BM_ShearStep/N:4000/threads:./friction:1' 4 \
#        old/build/bench/shearlab_bench build/bench/shearlab_bench
# SHEARLAB_BENCH_CACHE keeps the prepared states, so that every binary steps the very same
# configuration (by default a fresh folder, removed at the end: an old one may hold states of
# another protocol); MIN_TIME (default 0.5) is each benchmark's minimum time.
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: bash bench/alternate.sh FILTER ROUNDS BASELINE_BENCH OTHER_BENCH..." >&2
  exit 2
fi
filter=$1
rounds=$2
shift 2
times=$(mktemp)
output=$(mktemp)
errors=$(mktemp)
cleanup="rm -f '$times' '$output' '$errors'"
if [ -z "${SHEARLAB_BENCH_CACHE:-}" ]; then
  SHEARLAB_BENCH_CACHE=$(mktemp -d)
  cleanup="$cleanup; rm -rf '$SHEARLAB_BENCH_CACHE'"
fi
export SHEARLAB_BENCH_CACHE
mkdir -p "$SHEARLAB_BENCH_CACHE"
trap "$cleanup" EXIT
for ((r = 1; r <= rounds; ++r)); do
  for bin in "$@"; do
    if ! "$bin" --benchmark_filter="$filter" --benchmark_min_time="${MIN_TIME:-0.5}" \
      > "$output" 2> "$errors"; then
      echo "alternate.sh: $bin failed:" >&2
      cat "$errors" >&2
      exit 1
    fi
    awk -v bin="$bin" '/^BM_/ {print bin, $1, $2, $3}' "$output" >> "$times"
  done
done
python3 - "$times" "$@" << 'EOF'
import collections, statistics, sys
times, bins = sys.argv[1], sys.argv[2:]
rows, units = collections.defaultdict(list), {}
for line in open(times):
    binary, name, value, unit = line.split()
    rows[(name, binary)].append(float(value))
    units[name] = unit
for name in sorted({n for n, _ in rows}):
    missing = [b for b in bins if not rows[(name, b)]]
    if missing:
        print(f"{name}: not run by {', '.join(missing)}")
        continue
    base = statistics.median(rows[(name, bins[0])])
    print(name)
    for b in bins:
        m = statistics.median(rows[(name, b)])
        rounds = ", ".join(f"{v:g}" for v in rows[(name, b)])
        print(f"  {b}: median {m:g} {units[name]}  ({rounds})  ratio {m / base:.3f}")
EOF
