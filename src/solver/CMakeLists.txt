# The ARAP solver: weights, cells, rotation fits, the prefactored global step. No GL.
add_library(arapedit_solver
  solver_settings.cpp
  cotan_weights.cpp
  rotation_fit.cpp
  rotation_fit_x8.cpp
  arap_cells.cpp
  parallel_for.cpp
  mesh_edge_pattern.cpp
  vertex_locality_order.cpp
  supernodal_symbolic.cpp
  supernodal_cholesky.cpp
  sparse_cholesky.cpp
  anderson_acceleration.cpp
  affine_drag_response.cpp
  rigid_motion_fit.cpp
  claimed_answer.cpp
  arap_solver.cpp
  benchmark_scenario.cpp
  energies/vertex_adjacency.cpp
  energies/vertex_coloring.cpp
  energies/spokes_cells.cpp
  energies/spokes_rims_cells.cpp
  energies/ring_walker.cpp
  energies/r_ring_cells.cpp
  energies/ring_radius_estimate.cpp
  energies/sr_arap_local_step.cpp
  energies/material_local_step.cpp
)
target_include_directories(arapedit_solver PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_solver PUBLIC arapedit_geometry Threads::Threads PRIVATE arapedit_amd)
arapedit_strict_warnings(arapedit_solver)
# The eight-cell fit's kernel on AVX-512 where the building CPU has it (see the top file).
if(ARAPEDIT_NATIVE_ARCH AND ARAPEDIT_NATIVE_HAS_AVX512)
  target_sources(arapedit_solver PRIVATE rotation_fit_avx512.cpp)
  set_source_files_properties(rotation_fit_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
  set_source_files_properties(rotation_fit_x8.cpp PROPERTIES COMPILE_DEFINITIONS ARAPEDIT_AVX512_FIT)
endif()
