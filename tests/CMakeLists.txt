# Test binaries mirror src/: one doctest executable per layer, registered in CTest.
# ARAPEDIT_SHARED_MESHES points at ../shared/meshes; tests needing it skip with a message when absent.
get_filename_component(ARAPEDIT_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/meshes" ABSOLUTE)

add_library(arapedit_test_main STATIC test_main.cpp test_support.cpp)
target_include_directories(arapedit_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_test_main PUBLIC doctest::doctest arapedit_geometry)
target_compile_definitions(arapedit_test_main PUBLIC
  ARAPEDIT_SHARED_MESHES="${ARAPEDIT_SHARED_MESHES}"
  ARAPEDIT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ARAPEDIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARAPEDIT_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
arapedit_strict_warnings(arapedit_test_main)

# arapedit_add_test(NAME SOURCES src... LIBS lib... [LABELS l...] [ARGS arg...])
function(arapedit_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS;ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE arapedit_test_main ${ARG_LIBS})
  arapedit_strict_warnings(${name})
  add_test(NAME ${name} COMMAND ${name} ${ARG_ARGS})
  # A hang (e.g. a lost wakeup in the solver's pool) fails instead of holding CI: CTest's own
  # default is 10^7 s. The longest suite takes ~2 min under the sanitizers.
  set_tests_properties(${name} PROPERTIES TIMEOUT 900)
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

foreach(layer geometry solver session live render ui apps peer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt AND NOT layer IN_LIST ARAPEDIT_SKIP_LAYERS)
    add_subdirectory(${layer})
  endif()
endforeach()
