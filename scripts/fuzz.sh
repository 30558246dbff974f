#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan, tests/fuzz) and runs each one for
# SECONDS_PER_TARGET seconds (default 60) from a seed corpus made of the project's own files
# (assets/, tests/data/bad_input, tests/data/sessions, small handwritten .sel/.def/.dmat/.pose).
# Fails on any crash, sanitizer report, undocumented exception, timeout or out-of-memory.
# Everything a run writes (seeds, new corpus units, crash artifacts, logs) goes into one
# temporary folder: removed when every target passes, kept and printed when one fails.
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]
# Environment: FUZZ_BUILD_DIR (default build-fuzz), FUZZ_JOBS (fuzzers run at once, default
# nproc), FUZZ_TARGETS (space-separated subset, default all), FUZZ_KEEP=1 keeps the temp folder,
# FUZZ_TIMEOUT (seconds per input before libFuzzer calls it a hang, default 10: raise it for
# a niced run on a busy machine, where a starved process otherwise trips it spuriously).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
build="${FUZZ_BUILD_DIR:-build-fuzz}"
jobs="${FUZZ_JOBS:-$(nproc)}"
targets="${FUZZ_TARGETS:-fuzz_obj_reader fuzz_off_reader fuzz_ply_reader fuzz_session_reader fuzz_sel_def_reader fuzz_dmat_reader fuzz_pose_reader}"

echo "== fuzz: build ($build)"
# -O1 -g without NDEBUG: fast to build, and Eigen's and our own asserts stay armed.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS=-O1 -DARAPEDIT_BUILD_FUZZERS=ON -DARAPEDIT_SANITIZE=address,undefined \
  -DARAPEDIT_BUILD_GUI=OFF -DARAPEDIT_BUILD_BENCH=OFF -DARAPEDIT_BUILD_TESTS=OFF >/dev/null
# One goal when all are wanted, so make can build the harnesses in parallel.
if [ -z "${FUZZ_TARGETS:-}" ]; then goals=arapedit_fuzzers; else goals="$targets"; fi
cmake --build "$build" -j"$(nproc)" --target $goals

work="$(mktemp -d "${TMPDIR:-/tmp}/arapedit-fuzz.XXXXXX")"

# Seeds: copies of the project's files, so fuzzing never touches the originals.
seed() {  # seed TARGET FILE...
  mkdir -p "$work/seeds/$1"
  local t="$1"; shift
  for f in "$@"; do [ -f "$f" ] && cp "$f" "$work/seeds/$t/"; done
  return 0
}
seed fuzz_obj_reader assets/*.obj tests/data/bad_input/*.obj
seed fuzz_off_reader tests/data/bad_input/*.off tests/data/sessions/*.off
seed fuzz_ply_reader tests/data/bad_input/*.ply
seed fuzz_session_reader assets/*.session.json tests/data/sessions/*.json
mkdir -p "$work/seeds/fuzz_sel_def_reader" "$work/seeds/fuzz_dmat_reader"
s="$work/seeds/fuzz_sel_def_reader"
printf '0\n0\n1\n1\n2\n2\n' >"$s/six.sel"
printf '# fixed, free, handle\n0 1 2 # trailing comment\n1\r\n2\n' >"$s/comments.sel"
printf '1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n' >"$s/identity.def"
printf '# 90 degrees about z, then moved\n0 -1 0 0.5\n1 0 0 -2\n0 0 1 1e-3\n0 0 0 1\n' >"$s/rotation.def"
printf '0.866025 -0.5 0 0\n0.5 0.866025 0 0\n0 0 1 0\n0 0 0 1\n' >"$s/six_digits.def"
d="$work/seeds/fuzz_dmat_reader"
printf '1 4\n-1\n0\n1\n1\n' >"$d/column.dmat"
printf '3 1\n2 -1 0\n' >"$d/row.dmat"
printf '0 0\n1 3\n\0\0\0\0\0\0\xf0\xbf\0\0\0\0\0\0\0\0\0\0\0\0\0\0\xf0\x3f' >"$d/binary.dmat"
mkdir -p "$work/seeds/fuzz_pose_reader"
# One vertex at (1, -2, 0.5), as the editor writes it.
printf 'arapedit-pose 1 1\n\0\0\0\0\0\0\xf0\x3f\0\0\0\0\0\0\0\xc0\0\0\0\0\0\0\xe0\x3f' \
  >"$work/seeds/fuzz_pose_reader/one_vertex.pose"

dict_of() {  # the token dictionary of a target, if tests/fuzz has one
  local f="tests/fuzz/${1#fuzz_}.dict"
  f="${f%_reader.dict}.dict"
  [ -f "$f" ] && echo "-dict=$f"
  return 0
}
max_len_of() {
  case "$1" in
    fuzz_obj_reader | fuzz_off_reader | fuzz_ply_reader) echo 8192 ;;
    fuzz_session_reader) echo 4096 ;;
    *) echo 1024 ;;
  esac
}

# -timeout: any single input over 10 s is a hang (the readers are linear; inputs are <= 8 KiB;
# each spurious timeout seen on a starved niced run re-ran in under 0.5 s).
# -malloc_limit_mb: one allocation of 256 MiB from <= 8 KiB of input is a reader trusting a
# declared count. -rss_limit_mb bounds the whole process.
run_one() {
  local t="$1"
  mkdir -p "$work/corpus/$t" "$work/artifacts/$t"
  # shellcheck disable=SC2046
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    "$build/tests/fuzz/$t" "$work/corpus/$t" "$work/seeds/$t" $(dict_of "$t") \
    -max_total_time="$seconds" -max_len="$(max_len_of "$t")" -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 \
    -malloc_limit_mb=256 -print_final_stats=1 -artifact_prefix="$work/artifacts/$t/" \
    >"$work/$t.log" 2>&1
}

echo "== fuzz: $seconds s per target, $jobs at a time (work folder $work)"
failed=0
set -- $targets
while [ $# -gt 0 ]; do
  pids=() names=()
  for _ in $(seq "$jobs"); do
    [ $# -gt 0 ] || break
    run_one "$1" & pids+=($!) names+=("$1")
    shift
  done
  for i in "${!pids[@]}"; do
    t="${names[$i]}"
    if wait "${pids[$i]}"; then status=ok; else status=FAILED; failed=1; fi
    execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t.log" | tail -1)"
    printf '%-22s %-6s %5s s  %12s execs  %5s corpus units\n' "$t" "$status" "$seconds" "${execs:-?}" \
      "$(find "$work/corpus/$t" -type f | wc -l)"
    if [ "$status" = FAILED ]; then
      grep -E "ERROR|BUG|runtime error|Test unit written|SUMMARY" "$work/$t.log" | head -20 || true
    fi
  done
done

if [ "$failed" = 1 ]; then
  echo "fuzz: FAILED; logs and crashing inputs kept in $work"
  exit 1
fi
if [ "${FUZZ_KEEP:-0}" = 1 ]; then echo "fuzz: all targets passed; kept $work"; else rm -rf "$work"; echo "fuzz: all targets passed"; fi
