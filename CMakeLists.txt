cmake_minimum_required(VERSION 3.25)
project(arapedit VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ARAPEDIT_BUILD_GUI "Build the interactive editor (GLFW + Dear ImGui)" ON)
option(ARAPEDIT_BUILD_TESTS "Build the doctest suite" ON)
option(ARAPEDIT_BUILD_BENCH "Build the benchmark and the CGAL peer" ON)
option(ARAPEDIT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
# The solver's inner loops (3-column triangular solves, 3×3 fits) are written for the vector
# units; the project is built where it runs, so the default targets this machine's CPU.
option(ARAPEDIT_NATIVE_ARCH "Compile for the building machine's CPU (-march=native)" ON)
set(ARAPEDIT_SANITIZE "" CACHE STRING "Sanitizers: '', 'address,undefined' or 'thread'")
# Developer convenience: layers (src/ and tests/ folder names) to leave out of this build tree.
set(ARAPEDIT_SKIP_LAYERS "" CACHE STRING "Semicolon list of layers to skip, e.g. 'live;ui'")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ArapeditWarnings)
include(ArapeditSanitizers)

if(ARAPEDIT_NATIVE_ARCH)
  # Every target alike: Eigen's alignment assumptions must agree across translation units.
  # AVX-512 stays off: GCC 12 reports false maybe-uninitialized errors inside its AVX-512
  # intrinsics as Eigen uses them, and our 4-lane rows fit AVX2 exactly.
  add_compile_options(-march=native -mno-avx512f)
  # Where the CPU has AVX-512, the eight-lane rotation fit's kernel (solver/rotation_fit_avx512.cpp:
  # its own arithmetic on vector types, no Eigen) is compiled with it alone. Checked at every
  # configure: a build tree may move to another machine.
  include(CheckCXXSourceCompiles)
  unset(ARAPEDIT_NATIVE_HAS_AVX512 CACHE)
  set(CMAKE_REQUIRED_FLAGS "-march=native")
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512F\n#endif\nint main() { return 0; }"
                            ARAPEDIT_NATIVE_HAS_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
else()
  unset(ARAPEDIT_NATIVE_HAS_AVX512 CACHE)
  # Without AVX, GCC notes that passing the 32-byte Row4 (solver/simd_row.h) by value has a
  # different ABI than with it; the solver's inline helpers never cross such a boundary.
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
add_subdirectory(third_party)

# Layers in dependency order: geometry <- solver <- session <- live <- ui <- apps; render <- geometry.
foreach(layer geometry solver session live render)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${layer}/CMakeLists.txt AND NOT layer IN_LIST ARAPEDIT_SKIP_LAYERS)
    add_subdirectory(src/${layer})
  endif()
endforeach()
if(ARAPEDIT_BUILD_GUI AND EXISTS ${PROJECT_SOURCE_DIR}/src/ui/CMakeLists.txt AND NOT "ui" IN_LIST ARAPEDIT_SKIP_LAYERS)
  add_subdirectory(src/ui)
endif()
add_subdirectory(src/apps)
if(ARAPEDIT_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt AND NOT "bench" IN_LIST ARAPEDIT_SKIP_LAYERS)
  add_subdirectory(bench)
endif()

if(ARAPEDIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARAPEDIT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
