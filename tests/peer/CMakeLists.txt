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
endif()

# `arapedit bench live` as the CLI runs it: a short drag on the project's own bar.
if(TARGET arapedit_bench AND TARGET arapedit_live)
  add_test(NAME bench_live_smoke
    COMMAND arapedit bench live --mesh ${PROJECT_SOURCE_DIR}/assets/bar.obj --levels 0 --updates 20 --no-stop)
  set_tests_properties(bench_live_smoke PROPERTIES LABELS peer TIMEOUT 120
    PASS_REGULAR_EXPRESSION "latency p50 / p95.*converged after the drag.*CPU when idle")
endif()
