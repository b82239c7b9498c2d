#!/usr/bin/env bash
# Side by side, in one run on this machine: LAMMPS's granular pair style on the peer system of
# ../shared/peers/lammps (bidisperse disks, phi = 0.8, kn = 1000, kt = 500, affine drag,
# Lees-Edwards shear) and shearlab's frictional shear step (bench BM_ShearStep, rough walls at
# constant pressure, rotational drag) at the same N and core counts. Prints the median
# particle-steps/s of each and their ratio. Needs Debian's lammps and openmpi packages.
#   bash bench/compare_lammps.sh [REPS]          (default 3 repetitions each)
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-3}
peer=$(cd ../shared/peers/lammps && pwd)
command -v lmp >/dev/null || { echo "needs LAMMPS: apt-get install -y lammps" >&2; exit 2; }
[ -x build/bench/shearlab_bench ] || { echo "build first: bash tools/bootstrap.sh build" >&2; exit 2; }
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$peer/shear2d.in" "$work/"
export SHEARLAB_BENCH_CACHE=${SHEARLAB_BENCH_CACHE:-$work}  # prepare each state once

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

lammps_rate() {  # N ranks -> particle-steps/s of the sheared run (Loop time), one repetition
  local N=$1 np=$2 steps=$((120000000 / $1)) log="$work/log_$1_$2.lammps"
  if [ "$np" = 1 ]; then
    (cd "$work" && lmp -in shear2d.in -var N "$N" -var steps "$steps" -var drag affine -log "$log" -screen none)
  else
    (cd "$work" && mpirun -np "$np" --bind-to core lmp -in shear2d.in -var N "$N" -var steps "$steps" \
      -var drag affine -log "$log" -screen none)
  fi
  awk -v n="$N" -v s="$steps" '/^Loop time of/ {t=$4} END {printf "%.6g\n", n*s/t}' "$log"
}

shearlab_rate() {  # N threads -> particle-steps/s of one Google Benchmark repetition
  build/bench/shearlab_bench --benchmark_filter="BM_ShearStep/N:$1/threads:$2/friction:1/" \
    --benchmark_min_time=2 --benchmark_format=csv 2>/dev/null |
    awk -F, '/real_time",/ {r = $NF} END {print r}'
}

# Repetitions alternate LAMMPS and shearlab, so that both see the same machine (it is shared
# and noisy); the ratio is taken per repetition and its median reported.
printf "%-7s %-6s %-14s %-14s %-8s %s\n" N cores "LAMMPS ps/s" "shearlab ps/s" "ratio" "(ratios)"
for config in "1000 1" "4000 1" "4000 2" "16000 1" "16000 2"; do
  set -- $config
  ls=() ss=() rs=()
  for r in $(seq "$reps"); do
    l=$(lammps_rate "$1" "$2")
    s=$(shearlab_rate "$1" "$2")
    ls+=("$l") ss+=("$s") rs+=("$(awk -v a="$s" -v b="$l" 'BEGIN {printf "%.3f", a / b}')")
  done
  printf "%-7s %-6s %-14.4g %-14.4g %-8s %s\n" "$1" "$2" "$(printf '%s\n' "${ls[@]}" | median)" \
    "$(printf '%s\n' "${ss[@]}" | median)" "$(printf '%s\n' "${rs[@]}" | median)" "${rs[*]}"
done
echo "(medians of $reps alternating repetitions; LAMMPS: Loop time of the sheared run;"
echo " shearlab: BM_ShearStep, frictional, >= 2 s per repetition)"
