# Unit tests of the editor logic (no GL, no window) and the Xvfb end-to-end tests.
if(NOT TARGET arapedit_ui)
  return()
endif()
arapedit_add_test(test_ui
  SOURCES
    test_screen_view.cpp
    test_picking.cpp
    test_selection.cpp
    test_gizmo.cpp
    test_modal_transform.cpp
    test_undo_stack.cpp
    test_camera_controller.cpp
    test_energy_history.cpp
    test_distortion_worker.cpp
    test_stiffness_brush.cpp
    test_editor_document.cpp
    test_selection_import.cpp
    test_recovery.cpp
    test_file_browser.cpp
  LIBS arapedit_ui
  LABELS ui)

# End-to-end: the real editor in Xvfb, driven by X events from xdotool (tests/e2e).
# with_xvfb.py gives it a private Xvfb on a display number Xvfb itself found free.
find_program(ARAPEDIT_XVFB Xvfb)
find_program(ARAPEDIT_XDOTOOL xdotool)
find_program(ARAPEDIT_IMPORT import)
find_package(Python3 COMPONENTS Interpreter)
if(TARGET arapedit AND ARAPEDIT_XVFB AND ARAPEDIT_XDOTOOL AND ARAPEDIT_IMPORT AND Python3_Interpreter_FOUND)
  add_test(NAME editor_e2e
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/e2e/with_xvfb.py --screen 1600x1000x24 --
            ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/e2e/editor_e2e.py
            --arapedit $<TARGET_FILE:arapedit> --out ${CMAKE_CURRENT_BINARY_DIR}/e2e)
  # The longest test by far (2-3 min): a high cost starts it first in a fresh tree, where CTest
  # has no timings yet and would start it last, behind the rest of a parallel run.
  set_tests_properties(editor_e2e PROPERTIES LABELS "e2e;ui" TIMEOUT 420 COST 1000)
else()
  message(STATUS "arapedit: editor_e2e skipped (needs Xvfb, xdotool, ImageMagick import, python3)")
endif()

# The editor's background open: its job and thread, without a window.
if(TARGET arapedit_editor_app)
  arapedit_add_test(test_editor_open
    SOURCES test_background_open.cpp
    LIBS arapedit_editor_app
    LABELS ui)
endif()
