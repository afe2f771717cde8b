#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets with clang in build-fuzz and runs each on its seed corpus for
# a bounded time, printing per target the executions, the seconds and what it found.
#   fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]     default 60 s, every target
# New corpus entries go to build-fuzz/corpus/<target>/ (the committed seeds in fuzz/corpus/
# are only read); crashing inputs to build-fuzz/crashes/<target>/. A crash found here is kept
# as a regression test in tests/test_fuzz_regressions.cpp (inputs in fuzz/crashes/).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
build=${POLYVOL_FUZZ_BUILD_DIR:-build-fuzz}
cxx=${CXX_FUZZ:-$(command -v clang++-14 || command -v clang++)}
all=(plot3d_grid plot3d_q plot3d_function vtk_legacy vtk_xml gmsh tetgen medit off surface
     csv_points node_points transfer_function)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DPOLYVOL_BUILD_FUZZ=ON -DPOLYVOL_BUILD_TESTS=OFF \
  -DPOLYVOL_BUILD_BENCH=OFF -DPOLYVOL_BUILD_EXAMPLES=OFF -DPOLYVOL_WITH_TETGEN=OFF >/dev/null
cmake --build "$build" --parallel "${POLYVOL_FUZZ_JOBS:-2}" --target "${targets[@]/#/fuzz_}"

printf '%-18s %12s %8s %8s %s\n' target executions seconds found corpus
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  crashes="$build/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  log="$build/fuzz_$t.log"
  before=$(find "$crashes" -type f | wc -l)
  start=$(date +%s)
  # -rss_limit_mb / -malloc_limit_mb: a reader that believes a header's absurd count and
  # allocates for it is a finding too. A crash ends the run (libFuzzer's default).
  set +e
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
  LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp:print_suppressions=0 \
    "$build/fuzz/fuzz_$t" "$corpus" "fuzz/corpus/$t" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=16384 -print_final_stats=1 \
      -artifact_prefix="$crashes/" >"$log" 2>&1
  set -e
  elapsed=$(( $(date +%s) - start ))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  found=$(( $(find "$crashes" -type f | wc -l) - before ))
  printf '%-18s %12s %8s %8s %s\n' "$t" "${execs:-?}" "$elapsed" "$found" "$(find "$corpus" -type f | wc -l) files"
done
