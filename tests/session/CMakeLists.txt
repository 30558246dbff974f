# Session layer tests: the session file (round trip, atomic save, validation, versions), the
# bad-input corpus in tests/data/sessions, the .sel/.def and .dmat importers on the real shared
# files, and deformations driven by sessions.
arapedit_add_test(session_tests
  SOURCES session_file_test.cpp session_validation_test.cpp session_corpus_test.cpp
          session_import_test.cpp session_deform_test.cpp session_pose_test.cpp saved_claim_test.cpp
  LIBS arapedit_session
  LABELS session)
# Own binary: allocation_counter.cpp replaces operator new to bound what the readers allocate on hostile input.
arapedit_add_test(session_alloc_test SOURCES session_alloc_test.cpp ../allocation_counter.cpp LIBS arapedit_session LABELS session)

# deform / render --session starting from the pose saved beside the session (project assets only).
find_package(Python3 COMPONENTS Interpreter)
if(TARGET arapedit AND Python3_Interpreter_FOUND)
  add_test(NAME session_cli_deform_from_saved_pose
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_saved_pose_test.py $<TARGET_FILE:arapedit>
            ${PROJECT_SOURCE_DIR}/assets ${CMAKE_CURRENT_BINARY_DIR}/output/saved_pose)
  set_tests_properties(session_cli_deform_from_saved_pose PROPERTIES LABELS session)
  add_test(NAME session_cli_relink
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_relink_test.py $<TARGET_FILE:arapedit>
            ${PROJECT_SOURCE_DIR}/assets ${CMAKE_CURRENT_BINARY_DIR}/output/relink)
  set_tests_properties(session_cli_relink PROPERTIES LABELS session)
  add_test(NAME session_cli_info_wide_names
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_info_wide_names_test.py $<TARGET_FILE:arapedit>
            ${PROJECT_SOURCE_DIR}/assets ${CMAKE_CURRENT_BINARY_DIR}/output/info_wide_names)
  set_tests_properties(session_cli_info_wide_names PROPERTIES LABELS session)
endif()

# `session info` on the project's own demo: the columns line up whatever the names' lengths; a
# mesh named where the session belongs is said to be one.
if(TARGET arapedit)
  add_test(NAME session_cli_info_columns COMMAND arapedit session info ${PROJECT_SOURCE_DIR}/assets/cactus.session.json)
  set_tests_properties(session_cli_info_columns PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "\n  base          anchor  154 vertices\n  right arm tip movable 135 vertices\n"
    FAIL_REGULAR_EXPRESSION "error")
  add_test(NAME session_cli_info_without_a_file COMMAND arapedit session info)
  set_tests_properties(session_cli_info_without_a_file PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "session info: name the session file: arapedit session info S.json")
  add_test(NAME session_cli_export_without_a_file COMMAND arapedit session export-constraints -o never.txt)
  set_tests_properties(session_cli_export_without_a_file PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "session export-constraints: name the session file")
  # The editor's own flags echo a refused value (checked before any window opens).
  add_test(NAME editor_cli_echoes_refused_value COMMAND arapedit --msaa 99)
  set_tests_properties(editor_cli_echoes_refused_value PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "--msaa expects an integer in 0..16, got '99'")
  # Without a display, a file that does not exist is named beside the display's error.
  if(ARAPEDIT_BUILD_GUI)
    add_test(NAME editor_cli_no_display_names_missing_file
      COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY $<TARGET_FILE:arapedit> no-such-mesh.obj)
    set_tests_properties(editor_cli_no_display_names_missing_file PROPERTIES LABELS session
      PASS_REGULAR_EXPRESSION "cannot initialise GLFW .*; and no-such-mesh.obj does not exist")
  endif()
  add_test(NAME session_cli_info_of_a_mesh COMMAND arapedit session info ${PROJECT_SOURCE_DIR}/assets/cactus.obj)
  set_tests_properties(session_cli_info_of_a_mesh PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "cactus.obj: a mesh \\(.obj\\), not a session")
  # relink reads the session without its mesh (it may have moved), through the same reader.
  add_test(NAME session_cli_relink_of_a_mesh
    COMMAND arapedit session relink ${PROJECT_SOURCE_DIR}/assets/cactus.obj --mesh ${PROJECT_SOURCE_DIR}/assets/cactus.obj
            -o ${CMAKE_CURRENT_BINARY_DIR}/never_written.session.json)
  set_tests_properties(session_cli_relink_of_a_mesh PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "cactus.obj: a mesh \\(.obj\\), not a session" FAIL_REGULAR_EXPRESSION "wrote ")
endif()

# `session info` checks what the solving commands check: groups whose transform throws a vertex
# a million mesh sizes away fail it (it had said the session matched), after what it can show.
if(TARGET arapedit)
  set(far_out ${CMAKE_CURRENT_BINARY_DIR}/output/session_far)
  file(MAKE_DIRECTORY ${far_out})
  file(COPY ${PROJECT_SOURCE_DIR}/assets/bar.obj DESTINATION ${far_out})
  file(READ ${PROJECT_SOURCE_DIR}/assets/bar.session.json bar_session)
  string(REPLACE "\"translation\": [-3.4267566324063443, 0.0, 6.155709777190913]" "\"translation\": [1e300, 0.0, 0.0]"
         far_session "${bar_session}")
  if(far_session STREQUAL bar_session)
    message(FATAL_ERROR "assets/bar.session.json: the tip's translation changed; update tests/session/CMakeLists.txt")
  endif()
  file(WRITE ${far_out}/far.session.json "${far_session}")
  add_test(NAME session_cli_info_of_far_groups COMMAND arapedit session info ${far_out}/far.session.json)
  set_tests_properties(session_cli_info_of_far_groups PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "2 groups:.*error: .*far.session.json: groups\\[1\\] \\('tip'\\): its transform puts vertex [0-9]+ 1e\\+300 from the mesh's centre")
endif()

# The `arapedit session ...` command line on the shared cactus (skipped without ../shared).
if(TARGET arapedit AND EXISTS ${ARAPEDIT_SHARED_MESHES}/cactus.sel)
  set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/output/session_cli)
  file(MAKE_DIRECTORY ${cli_out})
  add_test(NAME session_cli_import_sel
    COMMAND arapedit session import --mesh ${ARAPEDIT_SHARED_MESHES}/cactus.off
            --sel ${ARAPEDIT_SHARED_MESHES}/cactus.sel --def ${ARAPEDIT_SHARED_MESHES}/cactus.def
            -o ${cli_out}/cactus.session.json)
  set_tests_properties(session_cli_import_sel PROPERTIES LABELS session FIXTURES_SETUP session_cli
    PASS_REGULAR_EXPRESSION "fixed +anchor +68 vertices.*handle +movable +87 vertices")
  add_test(NAME session_cli_import_sel_names_def_beside
    COMMAND arapedit session import --mesh ${ARAPEDIT_SHARED_MESHES}/cactus.off
            --sel ${ARAPEDIT_SHARED_MESHES}/cactus.sel -o ${cli_out}/cactus_at_rest.session.json)
  set_tests_properties(session_cli_import_sel_names_def_beside PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "cactus.def beside the selection was not read: the handle stays at rest \\(pass --def")
  # A .def that throws the handle a million mesh sizes away: named, and nothing written.
  file(WRITE ${cli_out}/far.def "1 0 0 1e300\n0 1 0 0\n0 0 1 0\n0 0 0 1\n")
  add_test(NAME session_cli_import_refuses_far_def
    COMMAND arapedit session import --mesh ${ARAPEDIT_SHARED_MESHES}/cactus.off
            --sel ${ARAPEDIT_SHARED_MESHES}/cactus.sel --def ${cli_out}/far.def -o ${cli_out}/far_def.session.json)
  set_tests_properties(session_cli_import_refuses_far_def PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "far.def: groups\\[1\\] \\('handle'\\): its transform puts vertex [0-9]+ 1e\\+300"
    FAIL_REGULAR_EXPRESSION "wrote")
  add_test(NAME session_cli_import_wants_json
    COMMAND arapedit session import --mesh ${ARAPEDIT_SHARED_MESHES}/cactus.off
            --sel ${ARAPEDIT_SHARED_MESHES}/cactus.sel -o ${cli_out}/cactus.session.txt)
  set_tests_properties(session_cli_import_wants_json PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "a session is JSON: name it \\*.json")
  add_test(NAME session_cli_export_constraints
    COMMAND arapedit session export-constraints ${cli_out}/cactus.session.json -o ${cli_out}/cactus.constraints.txt)
  set_tests_properties(session_cli_export_constraints PROPERTIES LABELS session FIXTURES_REQUIRED session_cli
    PASS_REGULAR_EXPRESSION "155 constraints from 2 groups")
  add_test(NAME session_cli_import_dmat
    COMMAND arapedit session import --mesh ${ARAPEDIT_SHARED_MESHES}/decimated-knight.off
            --dmat ${ARAPEDIT_SHARED_MESHES}/decimated-knight-selection.dmat -o ${cli_out}/knight.session.json)
  set_tests_properties(session_cli_import_dmat PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "3 groups")
  # Outputs that would destroy an input, or pass for a mesh, are refused (a copy of the mesh
  # stands in for the input, so a broken check overwrites nothing the project keeps).
  file(COPY ${ARAPEDIT_SHARED_MESHES}/cactus.off DESTINATION ${cli_out}/victim)
  add_test(NAME session_cli_import_refuses_its_input
    COMMAND arapedit session import --mesh ${cli_out}/victim/cactus.off --sel ${ARAPEDIT_SHARED_MESHES}/cactus.sel
            -o ${cli_out}/victim/cactus.off)
  set_tests_properties(session_cli_import_refuses_its_input PROPERTIES LABELS session
    PASS_REGULAR_EXPRESSION "is the input .*cactus.off; name another file")
  add_test(NAME session_cli_export_refuses_mesh_extension
    COMMAND arapedit session export-constraints ${cli_out}/cactus.session.json -o ${cli_out}/constraints.obj)
  set_tests_properties(session_cli_export_refuses_mesh_extension PROPERTIES LABELS session
    FIXTURES_REQUIRED session_cli PASS_REGULAR_EXPRESSION "has a mesh's extension")
  add_test(NAME session_cli_export_refuses_other_extension
    COMMAND arapedit session export-constraints ${cli_out}/cactus.session.json -o ${cli_out}/other.session.json)
  set_tests_properties(session_cli_export_refuses_other_extension PROPERTIES LABELS session
    FIXTURES_REQUIRED session_cli PASS_REGULAR_EXPRESSION "a constraints file is text: name it \\*.txt")
  add_test(NAME session_cli_refuses_sel_with_dmat
    COMMAND arapedit session import --mesh ${ARAPEDIT_SHARED_MESHES}/cactus.off
            --sel ${ARAPEDIT_SHARED_MESHES}/cactus.sel --dmat ${ARAPEDIT_SHARED_MESHES}/decimated-knight-selection.dmat
            -o ${cli_out}/never.json)
  set_tests_properties(session_cli_refuses_sel_with_dmat PROPERTIES LABELS session WILL_FAIL TRUE)
endif()
