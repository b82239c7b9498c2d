#!/usr/bin/env bash
# The window's frame rate while the engine runs flat out, and the engine's rate with the
# window open against the same engine headless, on the cores the window leaves free.
#   bash bench/gui_frame_rate.sh [BUILD_DIR] [N ...]      (default: build, 2000 20000)
# Needs xvfb-run (Debian: xvfb xauth). Each size: one headless run (--threads T) and one
# window session (--threads T, script: resume, wait, quit) with --stats; T = cores - 1.
# Prints frames/s (median), the 90th-percentile frame time, both engine rates and their ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(2000 20000)
bin="$build/shearlab"
out=${OUT:-/tmp/shearlab-gui-bench}
threads=$(($(nproc) > 1 ? $(nproc) - 1 : 1))
mkdir -p "$out"
command -v xvfb-run > /dev/null || { echo "gui_frame_rate: needs xvfb-run (apt-get install xvfb xauth)" >&2; exit 2; }

json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }

printf '%8s %10s %12s %10s %14s %16s %7s\n' N frames/s frame_p90_ms redraws/s window_Mps/s headless_Mps/s ratio
for n in "${sizes[@]}"; do
  # About 20 s of shear each way: the strain and the wait scale with the cost per step.
  strain=$(/usr/bin/python3 -c "print(round(max(0.02, 3000 / $n * 0.4), 3))")
  every=$(/usr/bin/python3 -c "print($strain / 5)")
  wait=$(/usr/bin/python3 -c "print(int(20 + $n / 1000))")
  "$bin" run presets/demo.json --set N="$n" --set sample_every="$every" --set strain="$strain" \
    --set preshear_strain=0 \
    --threads "$threads" --out "$out/headless-$n" --force > /dev/null 2>&1
  headless=$(json "$out/headless-$n/summary.json" "d['particle_steps_per_s']")
  printf 'resume\nwait %s\nquit\n' "$wait" > "$out/session-$n.txt"
  xvfb-run -a -s "-screen 0 1600x1000x24" "$bin" gui presets/demo.json --set N="$n" \
    --set strain=1000 --set preshear_strain=0 --threads "$threads" --out "$out/gui-$n" --force \
    --script "$out/session-$n.txt" --stats "$out/gui-$n.json" --size 1600x1000 > /dev/null 2>&1
  fps=$(json "$out/gui-$n.json" "round(d['frames_per_s_median'], 1)")
  p90=$(json "$out/gui-$n.json" "round(d['frame_ms_p90'], 1)")
  window=$(json "$out/gui-$n.json" "d['engine_particle_steps_per_s']")
  redraws=$(json "$out/gui-$n.json" "round(d['view_redraws_per_s'], 1)")
  /usr/bin/python3 -c "
w, h = $window, $headless
print('%8d %10s %12s %10s %14.2f %16.2f %7.2f' % ($n, '$fps', '$p90', '$redraws', w / 1e6, h / 1e6, w / h))"
done
echo "(threads: $threads of $(nproc) cores; GL: $(json "$out/gui-${sizes[0]}.json" "d['gl']"))"
