# Live solve session tests. The primitives (triple buffer, mailbox, latest-wins worker, frame packing) are tested
# without the solver; the session and stress tests need arapedit_live.
arapedit_add_test(arapedit_live_core_tests
  SOURCES triple_buffer_test.cpp live_mailbox_test.cpp live_frame_test.cpp latest_wins_worker_test.cpp
  LIBS arapedit_live_core
  LABELS live)
set(live_tests arapedit_live_core_tests)

if(TARGET arapedit_live)
  arapedit_add_test(arapedit_live_tests
    SOURCES live_session_test.cpp live_benchmark_test.cpp background_factorizer_test.cpp
    LIBS arapedit_live_benchmark
    LABELS live)
  # Issue 9's load test: 10,000 target updates and 100 structural changes on a 40k-vertex mesh
  # (smaller counts under ThreadSanitizer; ARAPEDIT_STRESS_UPDATES / _STRUCTURES / _VERTICES
  # override them).
  arapedit_add_test(arapedit_live_stress_tests
    SOURCES live_stress_test.cpp
    LIBS arapedit_live
    LABELS live stress)
  set_tests_properties(arapedit_live_stress_tests PROPERTIES TIMEOUT 1800)
  list(APPEND live_tests arapedit_live_tests arapedit_live_stress_tests)
endif()

if(ARAPEDIT_SANITIZE MATCHES "thread")
  # Narrow suppressions for uninstrumented system libraries only (see tsan.supp).
  set_tests_properties(${live_tests} PROPERTIES ENVIRONMENT
    "TSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp halt_on_error=1 second_deadlock_stack=1")
endif()
