#!/usr/bin/env bash
# The window's frame rate while the engine runs flat out, and the engine's rate with the
# window open against the same engine headless, on the cores the window leaves free.
#   bash bench/gui_frame_rate.sh [BUILD_DIR] [N ...]      (default: build, 2000 20000)
#   ROUNDS=3 (default): each round runs, per size, one headless run and one window session
#   (--threads T, T = cores - 1; script: resume, wait, quit; --stats), interleaved so the
#   machine's load drifts across both; the table gives medians over the rounds.
# Needs xvfb-run (Debian: xvfb xauth).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(2000 20000)
rounds=${ROUNDS:-3}
bin="$build/shearlab"
out=${OUT:-/tmp/shearlab-gui-bench}
threads=$(($(nproc) > 1 ? $(nproc) - 1 : 1))
mkdir -p "$out"
rm -f "$out"/results-*.txt
command -v xvfb-run > /dev/null || {
  echo "gui_frame_rate: needs xvfb-run (apt-get install xvfb xauth)" >&2
  exit 2
}
py=/usr/bin/python3
field() { $py -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$@"; }

for r in $(seq "$rounds"); do
  for n in "${sizes[@]}"; do
    # About 20 s of stepping each way: the strain and the wait scale with the cost per step.
    strain=$($py -c "print(round(max(0.02, 3000 / $n * 0.4), 3))")
    every=$($py -c "print($strain / 5)")
    wait=$($py -c "print(int(20 + $n / 1000))")
    "$bin" run presets/demo.json --set N="$n" --set sample_every="$every" --set strain="$strain" \
      --set preshear_strain=0 --threads "$threads" --out "$out/headless-$n" --force > /dev/null 2>&1
    printf 'resume\nwait %s\nquit\n' "$wait" > "$out/session-$n.txt"
    xvfb-run -a -s "-screen 0 1600x1000x24" "$bin" gui presets/demo.json --set N="$n" \
      --set strain=1000 --set preshear_strain=0 --threads "$threads" --out "$out/gui-$n" \
      --force --script "$out/session-$n.txt" --stats "$out/gui-$n.json" --size 1600x1000 \
      > /dev/null 2>&1
    g="$out/gui-$n.json"
    echo "$(field "$g" frames_per_s_median) $(field "$g" frame_ms_p90)" \
      "$(field "$g" view_redraws_per_s) $(field "$g" engine_particle_steps_per_s)" \
      "$(field "$out/headless-$n/summary.json" particle_steps_per_s)" >> "$out/results-$n.txt"
  done
done

echo "medians of $rounds rounds (threads: $threads of $(nproc) cores; GL: $(field "$out/gui-${sizes[0]}.json" gl))"
printf '%8s %10s %13s %10s %13s %15s %7s  %s\n' N frames/s frame_p90_ms redraws/s window_Mps headless_Mps ratio "ratio per round"
for n in "${sizes[@]}"; do
  $py - "$out/results-$n.txt" "$n" << 'EOP'
import statistics as st, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1])]
med = [st.median(c) for c in zip(*rows)]
ratios = " ".join("%.2f" % (r[3] / r[4]) for r in rows)
print("%8s %10.1f %13.1f %10.1f %13.2f %15.2f %7.2f  %s" % (
    sys.argv[2], med[0], med[1], med[2], med[3] / 1e6, med[4] / 1e6, med[3] / med[4], ratios))
EOP
done
