# Geometry and IO: meshes, file formats, topology. No GL, no threads.
add_library(arapedit_geometry
  mesh.cpp
  atomic_file.cpp
  file_reading.cpp
  mesh_io.cpp
  mesh_io_common.cpp
  mesh_normals.cpp
  vertex_normals.cpp
  number_parsing.cpp
  mesh_simplification.cpp
  mesh_topology.cpp
  mesh_validation.cpp
  obj_io.cpp
  off_io.cpp
  ply_io.cpp
  procedural_shapes.cpp
  terminal_columns.cpp
)
target_include_directories(arapedit_geometry PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_geometry PUBLIC Eigen3::Eigen PRIVATE arapedit_tinyobj)
arapedit_strict_warnings(arapedit_geometry)
