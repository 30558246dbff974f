# The live solve session: worker thread, latest-wins mailbox, background factorizer, triple
# buffer of frames. Depends on geometry and solver only (no GL).

# The concurrency primitives and the frame format need no solver (the frames' normals come from
# geometry): they build and are tested on their own.
add_library(arapedit_live_core
  live_frame.cpp
  live_mailbox.cpp
  thread_priority.cpp
)
target_include_directories(arapedit_live_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_live_core PUBLIC arapedit_geometry Eigen3::Eigen Threads::Threads)
arapedit_strict_warnings(arapedit_live_core)

if(TARGET arapedit_solver)
  add_library(arapedit_live
    background_factorizer.cpp
    live_session.cpp
  )
  target_include_directories(arapedit_live PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(arapedit_live PUBLIC arapedit_live_core arapedit_solver arapedit_geometry)
  arapedit_strict_warnings(arapedit_live)

  # `arapedit bench live`'s measurement (it prints its report): apart, so the editor and every
  # other user of the session links no benchmark.
  add_library(arapedit_live_benchmark live_benchmark.cpp)
  target_include_directories(arapedit_live_benchmark PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(arapedit_live_benchmark PUBLIC arapedit_live)
  arapedit_strict_warnings(arapedit_live_benchmark)
endif()
