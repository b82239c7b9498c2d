#!/usr/bin/env bash
# The test suite under sanitizers, run by .ci/run after the main (Release) tests.
#   1. AddressSanitizer + UndefinedBehaviorSanitizer (SHEARLAB_SANITIZE=ON, the default
#      compiler, -O1 -g) in build-asan/: the whole suite (about 4 minutes on 2 cores).
#   2. ThreadSanitizer on the threaded tests in build-tsan/, with clang and LLVM's OpenMP
#      runtime plus its Archer tool, which tells TSan about OpenMP barriers (with libgomp TSan
#      sees none of them and reports every force pass as a race). Skipped, with the reason,
#      when clang, libomp or libarcher is missing.
# Usage: bash tools/ci-sanitizers.sh [asan|tsan|all]    (default all)
# Build folders: $ASAN_DIR (build-asan), $TSAN_DIR (build-tsan).
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
jobs=$(nproc 2>/dev/null || echo 2)
# The window's tests run in the Release suite: under ASan, Mesa's and X's own leaks would fail them.
configure_flags=(-DSHEARLAB_OFFSCREEN=OFF -DSHEARLAB_BENCH=OFF -DSHEARLAB_GUI_TESTS=OFF)
targets=(--target shearlab shearlab_tests shearlab_regression_reference)

asan_dir=${ASAN_DIR:-build-asan}
tsan_dir=${TSAN_DIR:-build-tsan}

# Threaded code: the force kernel and integrator on 2 threads (and the rows moved inside the
# force pass on up to 5), in-process and in the binary;
# the engine thread with its command queue and snapshots.
# Not the regression references: they are GCC's numbers, and the start (wall strips settled
# by 50,000 chaotic steps) carries clang's different rounding far beyond their tolerance; the
# two-thread force pass is covered by Determinism.ThreadCount (1 vs 2 threads in one binary).
TSAN_FILTER='ThreadTeam.*:PairPasses.*:ExplicitStep.*:*/ExplicitStepIn.*:Determinism.ThreadCountDoesNotChangeTheResult:Cli.SigintCheckpointsAndResumeIsBitIdentical:EngineThread.*:Replay.*'

run_asan() {
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer"
  cmake -S . -B "$asan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DSHEARLAB_SANITIZE=ON "${configure_flags[@]}" > /dev/null
  cmake --build "$asan_dir" -j"$jobs" "${targets[@]}"
  ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$asan_dir" --output-on-failure -j"$jobs"
}

run_tsan() {
  echo "== ThreadSanitizer (threaded tests)"
  local archer
  archer=$(ls /usr/lib/llvm-*/lib/libarcher.so 2> /dev/null | sort -V | tail -n 1 || true)
  if ! command -v clang++ > /dev/null || [ -z "$archer" ] ||
    ! echo 'int main() {}' | clang++ -fsanitize=thread -x c++ - -o "${TMPDIR:-/tmp}/tsan-probe.$$" 2> /dev/null; then
    echo "ci-sanitizers: ThreadSanitizer cannot run here: needs clang++ with its TSan runtime and" \
      "LLVM's OpenMP with Archer (Debian: clang libclang-rt-dev libomp-dev); with libgomp TSan" \
      "cannot see OpenMP barriers" >&2
    # On a developer's machine that is a skip; in CI a missing sanitizer must not pass unseen.
    [ -n "${CI:-}" ] && return 1
    echo "ci-sanitizers: ThreadSanitizer SKIPPED" >&2
    return 0
  fi
  rm -f "${TMPDIR:-/tmp}/tsan-probe.$$"
  cmake -S . -B "$tsan_dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS="-fsanitize=thread" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" "${configure_flags[@]}" > /dev/null
  cmake --build "$tsan_dir" -j"$jobs" "${targets[@]}"
  # Archer is loaded through OMPT; it needs TSan to skip the uninstrumented runtime itself.
  OMP_TOOL_LIBRARIES="$archer" TSAN_OPTIONS="ignore_noninstrumented_modules=1 halt_on_error=1" \
    "$tsan_dir"/tests/shearlab_tests --gtest_filter="$TSAN_FILTER"
}

case "$what" in
  asan) run_asan ;;
  tsan) run_tsan ;;
  all) run_asan && run_tsan ;;
  *)
    echo "usage: bash tools/ci-sanitizers.sh [asan|tsan|all]" >&2
    exit 2
    ;;
esac
