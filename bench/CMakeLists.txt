# The CGAL peer (arapedit_peer_cgal) and the benchmark behind `arapedit bench` (arapedit_bench).
#
# CGAL 5.5 is header-only; CGAL::CGAL brings its Boost headers and GMP/MPFR link lines. The
# peer's translation unit is always optimised (-O3 -DNDEBUG -DCGAL_NDEBUG), whatever the build
# type, so a Debug or sanitizer build never measures CGAL with its assertions on.
find_package(CGAL 5.5 REQUIRED)

add_library(arapedit_peer_cgal STATIC peer_cgal.cpp peer_cgal.h)
# Alone in its unit under a unity build: CGAL's headers are its own, and GCC (-Wsubobject-linkage)
# takes a type from an anonymous namespace in an included file for one in a header.
set_source_files_properties(peer_cgal.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(arapedit_peer_cgal PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_peer_cgal PUBLIC Eigen3::Eigen arapedit_geometry PRIVATE CGAL::CGAL)
# CGAL_EIGEN3_ENABLED selects Eigen's SparseLU and polar-rotation traits as CGAL's defaults.
target_compile_definitions(arapedit_peer_cgal PRIVATE CGAL_EIGEN3_ENABLED NDEBUG CGAL_NDEBUG)
# Appended after the build type's flags, so they win over -O0/-g of Debug.
target_compile_options(arapedit_peer_cgal PRIVATE -O3)
# CGAL's own include directories as SYSTEM so its headers cannot trip our -Werror.
get_target_property(_cgal_includes CGAL::CGAL INTERFACE_INCLUDE_DIRECTORIES)
if(_cgal_includes)
  target_include_directories(arapedit_peer_cgal SYSTEM PRIVATE ${_cgal_includes})
endif()
arapedit_strict_warnings(arapedit_peer_cgal)

# The benchmark behind `arapedit bench`. Linked into the app from here (the app's own link line
# only names the peer) with ARAPEDIT_HAS_BENCH so src/apps/cli/bench_command.cpp compiles the
# real command; a build without bench/ keeps the stub.
find_package(nlohmann_json 3 REQUIRED)
get_filename_component(_arapedit_meshes "${PROJECT_SOURCE_DIR}/../shared/meshes" ABSOLUTE)
add_library(arapedit_bench STATIC
  bench_metrics.cpp bench_metrics.h
  bench_report.cpp bench_report.h
  bench_runner.cpp bench_runner.h
  bench_scenario.cpp bench_scenario.h
  child_process.cpp child_process.h
  machine_facts.cpp machine_facts.h
  peer_input.cpp peer_input.h
  peer_run.cpp peer_run.h
  text_format.cpp text_format.h
)
target_include_directories(arapedit_bench PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_bench
  PUBLIC arapedit_peer_cgal arapedit_solver arapedit_geometry nlohmann_json::nlohmann_json
  PRIVATE arapedit_session Threads::Threads)
target_compile_definitions(arapedit_bench
  PUBLIC ARAPEDIT_HAS_BENCH
  PRIVATE ARAPEDIT_DEFAULT_MESHES_DIR="${_arapedit_meshes}")
arapedit_strict_warnings(arapedit_bench)

if(TARGET arapedit)
  target_link_libraries(arapedit PRIVATE arapedit_bench)
endif()
