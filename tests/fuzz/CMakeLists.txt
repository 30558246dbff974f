# libFuzzer targets (ARAPEDIT_BUILD_FUZZERS=ON, clang only): the OBJ/OFF/PLY readers, the session
# reader, the .sel/.def and .dmat importers and the session's pose file, each fed arbitrary bytes
# from memory.
# scripts/fuzz.sh configures a tree with -DARAPEDIT_SANITIZE=address,undefined, builds the
# `arapedit_fuzzers` target and runs every fuzzer from a seed corpus made of the project's files.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ARAPEDIT_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT ARAPEDIT_SANITIZE MATCHES "address")
  message(WARNING "fuzzers without -DARAPEDIT_SANITIZE=address,undefined find crashes but not memory errors")
endif()
if(NOT TARGET arapedit_geometry OR NOT TARGET arapedit_session)
  message(FATAL_ERROR "the fuzzers need the geometry and session layers (check ARAPEDIT_SKIP_LAYERS)")
endif()

# The code under test, compiled again with coverage feedback for libFuzzer: the geometry and
# session layers' own source lists, plus the one solver file the session reader calls (the
# enum names); building the whole solver would only make the CI stage slower.
set(fuzz_subject_sources ${PROJECT_SOURCE_DIR}/src/solver/solver_settings.cpp)
foreach(layer geometry session)
  get_target_property(layer_sources arapedit_${layer} SOURCES)
  foreach(src IN LISTS layer_sources)
    if(NOT IS_ABSOLUTE ${src})
      set(src ${PROJECT_SOURCE_DIR}/src/${layer}/${src})
    endif()
    list(APPEND fuzz_subject_sources ${src})
  endforeach()
endforeach()
add_library(arapedit_fuzz_subjects STATIC ${fuzz_subject_sources})
target_include_directories(arapedit_fuzz_subjects PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_fuzz_subjects PUBLIC Eigen3::Eigen PRIVATE arapedit_tinyobj nlohmann_json::nlohmann_json)
target_compile_options(arapedit_fuzz_subjects PRIVATE -fsanitize=fuzzer-no-link)
arapedit_strict_warnings(arapedit_fuzz_subjects)

add_custom_target(arapedit_fuzzers)

# arapedit_add_fuzzer(NAME SOURCE): one libFuzzer executable linked with the code under test.
function(arapedit_add_fuzzer name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE arapedit_fuzz_subjects)
  arapedit_strict_warnings(${name})
  add_dependencies(arapedit_fuzzers ${name})
endfunction()

arapedit_add_fuzzer(fuzz_obj_reader fuzz_obj_reader.cpp)
arapedit_add_fuzzer(fuzz_off_reader fuzz_off_reader.cpp)
arapedit_add_fuzzer(fuzz_ply_reader fuzz_ply_reader.cpp)
arapedit_add_fuzzer(fuzz_session_reader fuzz_session_reader.cpp)
arapedit_add_fuzzer(fuzz_sel_def_reader fuzz_sel_def_reader.cpp)
arapedit_add_fuzzer(fuzz_dmat_reader fuzz_dmat_reader.cpp)
arapedit_add_fuzzer(fuzz_pose_reader fuzz_pose_reader.cpp)
