#!/bin/bash
# The sweep through a real Slurm: starts a one-node cluster (tools/slurm-cluster.sh), submits a
# four-point sweep as a job array, waits for it, collects the table, and checks it equals the
# same sweep run locally (every column but the wall time). Run as root; CI runs it after the
# unit tests. Usage: tools/slurm-check.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "${1:-$here/build}" && pwd)/shearlab
work=$(mktemp -d /tmp/shearlab-slurm-check.XXXXXX)
trap 'bash "$here/tools/slurm-cluster.sh" stop' EXIT

bash "$here/tools/slurm-cluster.sh"
cat > "$work/four.json" <<JSON
{"description": "four points, two chains: the Slurm check",
 "preset": "$here/presets/demo.json",
 "set": {"N": 100, "strain": 3},
 "grid": {"mu_p": [0, 1], "J": [0.1, 0.03]}}
JSON

"$bin" sweep "$work/four.json" --out "$work/local" --jobs 2 --quiet > "$work/local.out"
"$bin" sweep "$work/four.json" --out "$work/slurm" --slurm --submit | tee "$work/submit.out"
job=$(cat "$work/slurm/slurm/job_id")
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 1
done
if [ -n "$(squeue -h -j "$job" 2>/dev/null)" ]; then
  echo "slurm-check: job $job still queued or running after 10 minutes" >&2
  squeue >&2; exit 1
fi
"$bin" sweep --collect "$work/slurm" > "$work/collect.out"

/usr/bin/python3 - "$work/local/sweep.csv" "$work/slurm/sweep.csv" <<'PY'
import csv, sys
def table(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r.pop("wall_seconds")
    return rows
local, slurm = table(sys.argv[1]), table(sys.argv[2])
assert len(local) == 4, f"local sweep has {len(local)} rows, expected 4"
assert all(r["status"] == "done" for r in slurm), [(r["point"], r["status"], r["diagnosis"]) for r in slurm]
if local != slurm:
    for a, b in zip(local, slurm):
        for k in a:
            if a[k] != b[k]:
                print(f"slurm-check: {a['point']}: {k} local {a[k]} slurm {b[k]}")
    sys.exit("slurm-check: the Slurm table differs from the local one")
print(f"slurm-check: job array of 2 tasks gave the local table, {len(local)} points, every column but the wall time")
PY
rm -rf "$work"
