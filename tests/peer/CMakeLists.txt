# The CGAL peer and the benchmark's instruments (only when bench/ is built).
if(TARGET arapedit_bench)
  # The program the peer-process tests start (bench/child_process.h's run_in_new_process).
  add_executable(peer_process_fixture peer_process_fixture.cpp)
  target_link_libraries(peer_process_fixture PRIVATE arapedit_bench)
  arapedit_strict_warnings(peer_process_fixture)
  arapedit_add_test(peer_tests
    SOURCES peer_cgal_test.cpp bench_support_test.cpp
    LIBS arapedit_bench
    LABELS peer)
  add_dependencies(peer_tests peer_process_fixture)
  target_compile_definitions(peer_tests PRIVATE ARAPEDIT_PEER_PROCESS_FIXTURE="$<TARGET_FILE:peer_process_fixture>")
  add_test(NAME peer_bench_smoke
    COMMAND ${CMAKE_COMMAND} -DARAPEDIT=$<TARGET_FILE:arapedit> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/output
            -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.cmake)
  set_tests_properties(peer_bench_smoke PROPERTIES LABELS peer TIMEOUT 180)
  # Its options' mistakes are named before minutes of benchmark: a JSON output that would
  # replace an input (a copy of the mesh stands in), options that exclude each other.
  set(bench_cli_out ${CMAKE_CURRENT_BINARY_DIR}/output/bench_cli)
  file(COPY ${PROJECT_SOURCE_DIR}/assets/bar.obj DESTINATION ${bench_cli_out})
  add_test(NAME peer_cli_bench_json_refuses_input
    COMMAND arapedit bench --mesh ${bench_cli_out}/bar.obj --constraints ${PROJECT_SOURCE_DIR}/assets/bar.constraints.txt
            --no-peer --json ${bench_cli_out}/bar.obj)
  set_tests_properties(peer_cli_bench_json_refuses_input PROPERTIES LABELS peer
    PASS_REGULAR_EXPRESSION "bench: --json .*bar.obj is the input .*bar.obj; name another file"
    FAIL_REGULAR_EXPRESSION "precompute")
  add_test(NAME peer_cli_bench_json_folder_checked_first
    COMMAND arapedit bench --smoke --json ${bench_cli_out}/no-such-folder/x.json)
  set_tests_properties(peer_cli_bench_json_folder_checked_first PROPERTIES LABELS peer
    PASS_REGULAR_EXPRESSION "x.json: the folder .*no-such-folder does not exist" FAIL_REGULAR_EXPRESSION "precompute")
  # A custom scenario's target over a million mesh sizes away is named by its file and line
  # (as deform names it), before the bandwidth is measured.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/far.constraints.txt "1\n0 0 1e200 0\n")
  add_test(NAME peer_cli_bench_names_far_target
    COMMAND arapedit bench --mesh ${PROJECT_SOURCE_DIR}/assets/bar.obj
            --constraints ${CMAKE_CURRENT_BINARY_DIR}/far.constraints.txt --no-peer)
  set_tests_properties(peer_cli_bench_names_far_target PROPERTIES LABELS peer
    PASS_REGULAR_EXPRESSION "far.constraints.txt:2: the target of vertex 0 is 1e\\+200 from the mesh's centre"
    FAIL_REGULAR_EXPRESSION "memory bandwidth|precompute")
  add_test(NAME peer_cli_bench_smoke_refuses_scenario COMMAND arapedit bench --smoke --scenario armadillo16)
  set_tests_properties(peer_cli_bench_smoke_refuses_scenario PROPERTIES LABELS peer
    PASS_REGULAR_EXPRESSION "--smoke runs the generated bar; it takes no --scenario" FAIL_REGULAR_EXPRESSION "precompute")
endif()

# `arapedit bench live` as the CLI runs it: a short drag on the project's own bar.
if(TARGET arapedit_bench AND TARGET arapedit_live)
  add_test(NAME bench_live_smoke
    COMMAND arapedit bench live --mesh ${PROJECT_SOURCE_DIR}/assets/bar.obj --levels 0 --updates 20 --no-stop)
  set_tests_properties(bench_live_smoke PROPERTIES LABELS peer TIMEOUT 120
    PASS_REGULAR_EXPRESSION "latency p50 / p95.*converged after the drag.*CPU when idle")
  # A rate whose period overflowed had printed figures of a drag that never ran.
  add_test(NAME bench_live_refuses_tiny_rate
    COMMAND arapedit bench live --mesh ${PROJECT_SOURCE_DIR}/assets/bar.obj --levels 0 --rate 1e-300 --no-stop)
  set_tests_properties(bench_live_refuses_tiny_rate PROPERTIES LABELS peer
    PASS_REGULAR_EXPRESSION "--rate: must be a finite number in \\[1, 1000\\], got '1e-300'" FAIL_REGULAR_EXPRESSION "latency")
endif()
