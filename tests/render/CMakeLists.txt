# Render tests: camera math and colour maps without GL; loader, buffers, screenshots and
# meaning checks on an OSMesa context (no display needed).
arapedit_add_test(arapedit_render_tests
  SOURCES
    camera_test.cpp
    color_map_test.cpp
    gl_functions_test.cpp
    ground_grid_test.cpp
    golden_image.cpp
    png_io_test.cpp
    render_meaning_test.cpp
    render_scenes.cpp
    renderer_test.cpp
    scalar_range_test.cpp
    screenshot_test.cpp
  LIBS arapedit_render arapedit_session arapedit_solver
  LABELS render)

# `arapedit render` end to end: it writes a PNG, and bad input fails with a clear message.
if(TARGET arapedit)
  set(tetra ${CMAKE_CURRENT_SOURCE_DIR}/data/tetrahedron.off)
  set(shot ${CMAKE_CURRENT_BINARY_DIR}/output/cli_render.png)
  add_test(NAME arapedit_render_cli_writes_png
    COMMAND ${CMAKE_COMMAND} -DARAPEDIT=$<TARGET_FILE:arapedit> -DOUTPUT=${shot}
            "-DARGS=${tetra}|--size|320x200|--wireframe|--camera|20,10" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_render_test.cmake)
  add_test(NAME arapedit_render_cli_session_deformed
    COMMAND ${CMAKE_COMMAND} -DARAPEDIT=$<TARGET_FILE:arapedit> -DOUTPUT=${shot}.session.png
            "-DARGS=--session|${PROJECT_SOURCE_DIR}/assets/cactus.session.json|--deformed|--show-handles|--size|320x200"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_render_test.cmake)
  add_test(NAME arapedit_render_cli_distortion
    COMMAND ${CMAKE_COMMAND} -DARAPEDIT=$<TARGET_FILE:arapedit> -DOUTPUT=${shot}.distortion.png
            "-DARGS=--session|${PROJECT_SOURCE_DIR}/assets/cactus.session.json|--deformed|--color|distortion|--size|320x200"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_render_test.cmake)
  set_tests_properties(arapedit_render_cli_writes_png arapedit_render_cli_session_deformed
                       arapedit_render_cli_distortion PROPERTIES LABELS render)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME arapedit_render_cli_scale
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_render_scale_test.py $<TARGET_FILE:arapedit>
              ${PROJECT_SOURCE_DIR}/assets ${CMAKE_CURRENT_BINARY_DIR}/output/scale)
    set_tests_properties(arapedit_render_cli_scale PROPERTIES LABELS render)
  endif()
  # arapedit_render_cli_fails(NAME "EXPECTED MESSAGE REGEX" ARG...)
  function(arapedit_render_cli_fails name expect)
    string(REPLACE ";" "|" args "${ARGN}")  # a list cannot cross the command line
    add_test(NAME arapedit_render_cli_${name}
      COMMAND ${CMAKE_COMMAND} -DARAPEDIT=$<TARGET_FILE:arapedit> -DOUTPUT=${shot}.${name}.png
              "-DARGS=${args}" "-DEXPECT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect_failure.cmake)
    set_tests_properties(arapedit_render_cli_${name} PROPERTIES LABELS render)
  endfunction()
  arapedit_render_cli_fails(missing_mesh "no_such_mesh.obj" ${CMAKE_CURRENT_BINARY_DIR}/no_such_mesh.obj)
  arapedit_render_cli_fails(bad_size "--size '12by7'" ${tetra} --size 12by7)
  arapedit_render_cli_fails(huge_size "each in 1..8192" ${tetra} --size 8193x10)
  arapedit_render_cli_fails(bad_camera "'nope' is not a finite number" ${tetra} --camera 10,nope)
  arapedit_render_cli_fails(fov_nan "--fov: must be a finite number in \\[1, 170\\], got 'nan'" ${tetra} --fov nan)
  arapedit_render_cli_fails(fov_near_180 "--fov: must be a finite number in \\[1, 170\\], got '179.9999'" ${tetra} --fov 179.9999)
  arapedit_render_cli_fails(camera_far "--camera '0,0,1e300': distance 1e\\+300 is outside \\[1e-6, 1e6\\] times the mesh's size"
                            ${tetra} --camera 0,0,1e300)
  arapedit_render_cli_fails(camera_target_far "target is 1e\\+300 from the mesh's centre" ${tetra} --camera 0,0,1,1e300,0,0)
  arapedit_render_cli_fails(color_map_alone "--color-map colours the surface with --color distortion or stiffness"
                            ${tetra} --color-map rainbow)
  arapedit_render_cli_fails(camera_arity "expected YAW,PITCH" ${tetra} --camera 1,2,3,4)
  arapedit_render_cli_fails(handles_need_session "need --session" ${tetra} --show-handles)
  arapedit_render_cli_fails(mesh_and_session "not both" ${tetra} --session ${tetra})
  arapedit_render_cli_fails(bad_color "expected none, distortion or stiffness" ${tetra} --color heat)
  arapedit_render_cli_fails(color_needs_session "--color distortion needs --session" ${tetra} --color distortion)
  arapedit_render_cli_fails(bad_color_map "sequential" --session ${PROJECT_SOURCE_DIR}/assets/cactus.session.json
                            --color distortion --color-map nope)
  arapedit_render_cli_fails(bad_session "cactus.off" --session ${ARAPEDIT_SHARED_MESHES}/cactus.off)
endif()

# The window path draws with the same renderer; this test compares it with OSMesa and skips
# without a display. CTest runs it a second time in a private Xvfb, where it cannot skip.
if(TARGET arapedit_render_glfw)
  arapedit_add_test(arapedit_render_glfw_tests
    SOURCES glfw_context_test.cpp golden_image.cpp render_scenes.cpp
    LIBS arapedit_render_glfw arapedit_session arapedit_solver
    LABELS render)
  find_program(ARAPEDIT_XVFB Xvfb)
  find_package(Python3 COMPONENTS Interpreter)
  if(ARAPEDIT_XVFB AND Python3_Interpreter_FOUND)
    add_test(NAME arapedit_render_glfw_tests_xvfb
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/e2e/with_xvfb.py --
              $<TARGET_FILE:arapedit_render_glfw_tests>)
    set_tests_properties(arapedit_render_glfw_tests_xvfb PROPERTIES LABELS render
                         FAIL_REGULAR_EXPRESSION "skipped: no display")
  endif()
endif()
