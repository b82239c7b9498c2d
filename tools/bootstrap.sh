#!/usr/bin/env bash
# One command from a fresh Debian 12 machine: install what is missing, build (Release), then
#   demo  run presets/demo.json headless into runs/demo/ (logs, summary, final state, frames)
#   test  run the test suite (the command CI runs)
#   build only build
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-build}
case "$what" in demo | test | build) ;; *)
  echo "usage: bash tools/bootstrap.sh [demo|test|build]" >&2
  exit 2
  ;;
esac

mapfile -t packages < tools/debian-packages.txt
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "bootstrap: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" = 0 ] || sudo=sudo
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"

case "$what" in
  demo) ./build/shearlab run presets/demo.json --out runs/demo --force --frames --frames-every 0.25 ;;
  test) ctest --test-dir build --output-on-failure -j"$jobs" ;;
  build) ;;
esac
