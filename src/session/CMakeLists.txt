# Sessions: handle groups, session files, selection importers, the plain constraints format.
add_library(arapedit_session
  constraints_file.cpp
  handle_group.cpp
  mesh_fingerprint.cpp
  session_model.cpp
  session_file.cpp
  session_pose.cpp
  saved_claim.cpp
  sel_def_import.cpp
  dmat_import.cpp
)
target_include_directories(arapedit_session PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_session PUBLIC arapedit_geometry arapedit_solver PRIVATE nlohmann_json::nlohmann_json)
arapedit_strict_warnings(arapedit_session)

# Writes assets/bar.session.json and assets/cactus.session.json from the demo meshes.
add_executable(arapedit_make_demo_sessions tools/make_demo_sessions.cpp)
target_link_libraries(arapedit_make_demo_sessions PRIVATE arapedit_session)
arapedit_strict_warnings(arapedit_make_demo_sessions)
