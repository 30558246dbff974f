# Geometry layer tests: mesh IO (OBJ/OFF/PLY), the bad-input corpus, atomic writes, validation.
arapedit_add_test(geometry_mesh_io_test
  SOURCES mesh_io_test.cpp mesh_io_shared_meshes_test.cpp atomic_file_test.cpp mesh_validation_test.cpp
    mesh_topology_test.cpp mesh_simplification_test.cpp mesh_normals_test.cpp vertex_normals_test.cpp
    file_names_test.cpp text_blanks_test.cpp terminal_columns_test.cpp utf8_decode_test.cpp
  LABELS geometry)
# Own binary: allocation_counter.cpp replaces operator new to bound what a reader allocates on hostile input.
arapedit_add_test(geometry_bad_input_test SOURCES bad_input_corpus_test.cpp ../allocation_counter.cpp LABELS geometry)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/procedural_shapes_test.cpp)
  arapedit_add_test(geometry_procedural_shapes_test SOURCES procedural_shapes_test.cpp LABELS geometry)
endif()
