#!/usr/bin/env bash
# The README's workbench picture, drawn under Xvfb: sliding.json runs into the shear, is
# paused, mu_p is raised from 0.3 to 1, it runs on, is rewound to the last kept state and
# branched, runs a little more, and the window is captured with one disk inspected.
#   bash tools/workbench_screenshot.sh [BUILD_DIR] [OUT.png]   (default build, docs/images/workbench.png)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
png=${2:-docs/images/workbench.png}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/session.txt" << EOS
resume
wait 25            # the preparation, the pre-shear and some shear
pause
set mu_p 1.0       # raise the friction: more rolling contacts, mu and phi respond
resume
wait 25
pause
rewind 1           # back to the last state kept in memory
branch $work/branch
resume
wait 8
pause
select 612
screenshot $work/shot.png
quit
EOS
xvfb-run -a -s "-screen 0 1600x1000x24" "$build/shearlab" gui presets/sliding.json \
  --out "$work/run" --script "$work/session.txt" --size 1600x1000
cp "$work/shot.png" "$png"
echo "wrote $png"
