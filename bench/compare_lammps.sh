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

shearlab_rate() {  # N threads -> median particle-steps/s over the repetitions
  build/bench/shearlab_bench --benchmark_filter="BM_ShearStep/N:$1/threads:$2/friction:1/" \
    --benchmark_repetitions="$reps" --benchmark_min_time=1 --benchmark_format=csv 2>/dev/null |
    awk -F, '/_median"/ {for (i = 1; i <= NF; ++i) if ($i ~ /particle_steps_per_s/) c = i} 
             NR == 1 {for (i = 1; i <= NF; ++i) if ($i == "particle_steps_per_s") c = i}
             /_median"/ {print $c}'
}

printf "%-8s %-6s %-16s %-16s %s\n" N cores "LAMMPS ps/s" "shearlab ps/s" "ratio"
for config in "1000 1" "4000 1" "4000 2" "16000 1" "16000 2"; do
  set -- $config
  l=$(for r in $(seq "$reps"); do lammps_rate "$1" "$2"; done | median)
  s=$(shearlab_rate "$1" "$2")
  printf "%-8s %-6s %-16.4g %-16.4g %.2f\n" "$1" "$2" "$l" "$s" "$(echo "$s / $l" | bc -l)"
done
echo "(LAMMPS: Loop time of the sheared run, $reps reps, median; shearlab: Google Benchmark median of $reps)"
