#!/usr/bin/env bash
# Builds and runs every test: the Release suite (with the benchmark smoke run and the editor's
# end-to-end test under Xvfb), the non-GL layers' suites under ASan+UBSan (geometry, solver,
# session, live), and the threaded code (solver pool, live session) under TSan.
# Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs="$(nproc)"
# Ninja for new build trees (an existing tree keeps its generator): it compiles a test's files
# while the libraries it links are still linking, where make waits (a minute off the ASan build).
export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"
# The Release and ASan trees compile six files to a unit: the headers (Eigen, doctest, json) and
# their template instances once a batch, not once a file (two minutes off each build). The TSan
# and fuzz trees compile file by file, so a file that leans on another's includes still fails.
unity=(-DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=6)
# Each step's wall time, printed as it ends: CI has 30 minutes, and the log says where they went.
step_start=$SECONDS
took() { echo "-- $1 took $((SECONDS - step_start)) s (total $SECONDS s)"; step_start=$SECONDS; }

echo "== Release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${unity[@]}"
cmake --build build -j"$jobs"
took "Release build"
ctest --test-dir build --output-on-failure -j"$jobs"
took "Release tests"

echo "== ASan+UBSan build and tests"
# -O1 -g1 (ASan's own advice: readable reports, and the sanitized build takes far less time
# than at -O2 -g). Only what the selected tests run: the command-line tests (and the CLI with
# the renderer they need) run in the Release stage, and the fuzzers cover its parsers under
# ASan+UBSan. The malloc-counting test is left out: a sanitizer replaces malloc itself.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DARAPEDIT_SANITIZE=address,undefined "${unity[@]}" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DARAPEDIT_BUILD_BENCH=OFF -DARAPEDIT_BUILD_GUI=OFF
cmake --build build-asan -j"$jobs" --target geometry_mesh_io_test geometry_bad_input_test \
  geometry_procedural_shapes_test solver_tests solver_rotation_fit_fallback_tests solver_energies_tests \
  session_tests session_alloc_test arapedit_live_core_tests arapedit_live_tests
took "ASan+UBSan build"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp" \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" -L "geometry|solver|session|live" -LE "stress|peer" \
  -E "_cli_|solver_anderson_allocation_test"
took "ASan+UBSan tests"

echo "== TSan build and threaded tests"
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DARAPEDIT_SANITIZE=thread \
  -DARAPEDIT_BUILD_BENCH=OFF -DARAPEDIT_BUILD_GUI=OFF
cmake --build build-tsan -j"$jobs" --target solver_tests arapedit_live_core_tests arapedit_live_tests \
  arapedit_live_stress_tests
took "TSan build"
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/live/tsan.supp" \
  ctest --test-dir build-tsan --output-on-failure -j1 \
  -R "^(solver_tests|arapedit_live_core_tests|arapedit_live_tests|arapedit_live_stress_tests)$"
took "TSan tests"
echo "== Fuzzing: libFuzzer + ASan/UBSan on the file readers, 20 s per target (scripts/fuzz.sh)"
scripts/fuzz.sh 20
took "fuzzing (build and runs)"
echo "== all tests passed"
