# Runs `arapedit bench --smoke` and checks that it succeeds, prints both peers and writes the
# JSON with both peers' results. Invoked by CTest: cmake -DARAPEDIT=<exe> -DOUT=<dir> -P this.
file(MAKE_DIRECTORY "${OUT}")
set(json "${OUT}/bench_smoke.json")
file(REMOVE "${json}")
execute_process(COMMAND "${ARAPEDIT}" bench --smoke --json "${json}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "arapedit bench --smoke exited with ${rc}: ${err}")
endif()
foreach(pattern "arapedit +CGAL +arapedit/CGAL" "per iteration, warm +[0-9.]+ ms +[0-9.]+ ms"
        "precompute, median of 2 processes +[0-9.]+ m?s +[0-9.]+ m?s" "peak memory" "limit: factor [0-9,]+ nonzeros"
        "memory bandwidth")
  if(NOT out MATCHES "${pattern}")
    message(FATAL_ERROR "output lacks '${pattern}'")
  endif()
endforeach()
file(READ "${json}" doc)
string(JSON a_ok GET "${doc}" scenarios 0 arapedit ok)
string(JSON c_ok GET "${doc}" scenarios 0 cgal ok)
string(JSON c_iters GET "${doc}" scenarios 0 cgal iterations)
if(NOT a_ok OR NOT c_ok OR c_iters LESS 1)
  message(FATAL_ERROR "JSON: arapedit ok=${a_ok}, CGAL ok=${c_ok}, CGAL iterations=${c_iters}")
endif()
# Each peer's precompute timed in two processes (the smoke default), the median between them.
foreach(peer arapedit cgal)
  string(JSON samples LENGTH "${doc}" scenarios 0 ${peer} precompute_samples)
  if(NOT samples EQUAL 2)
    message(FATAL_ERROR "JSON: ${peer} has ${samples} precompute samples, expected 2")
  endif()
endforeach()
