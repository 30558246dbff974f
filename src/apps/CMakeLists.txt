# The single `arapedit` executable: headless subcommands, and the editor when built with the GUI.
add_executable(arapedit
  main.cpp
  huge_pages.cpp
  cli/deform_command.cpp
  cli/render_command.cpp
  cli/session_command.cpp
  cli/bench_command.cpp
)
target_include_directories(arapedit PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit PRIVATE CLI11::CLI11 arapedit_geometry arapedit_solver
  $<TARGET_NAME_IF_EXISTS:arapedit_session>
  $<TARGET_NAME_IF_EXISTS:arapedit_live_benchmark>
  $<TARGET_NAME_IF_EXISTS:arapedit_render>
  $<TARGET_NAME_IF_EXISTS:arapedit_peer_cgal>)
arapedit_strict_warnings(arapedit)
if(ARAPEDIT_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/editor/CMakeLists.txt)
  add_subdirectory(editor)  # defines arapedit_editor_app and links it into arapedit
endif()

# Generator of the project's own demo meshes in assets/ (see scripts/make_assets.sh).
add_executable(arapedit_make_demo_meshes tools/make_demo_meshes.cpp)
target_include_directories(arapedit_make_demo_meshes PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_make_demo_meshes PRIVATE arapedit_geometry)
arapedit_strict_warnings(arapedit_make_demo_meshes)

# Big-input test case (issue 9): a shared mesh subdivided to >= 2M vertices plus the benchmark
# scenario's constraints, written to a scratch folder for `arapedit deform`.
if(TARGET arapedit_session)
  add_executable(arapedit_make_big_mesh tools/make_big_mesh.cpp)
  target_include_directories(arapedit_make_big_mesh PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(arapedit_make_big_mesh PRIVATE arapedit_geometry arapedit_solver arapedit_session)
  arapedit_strict_warnings(arapedit_make_big_mesh)
endif()
