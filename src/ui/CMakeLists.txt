# The editor's logic without GL calls: picking (BVH), selection, gizmo math, modal transforms,
# undo, the editor document and state. The app (src/apps/editor) draws it and feeds it input.
# It links arapedit_render for OrbitCamera (render/camera.h, plain math) only.
add_library(arapedit_ui
  screen_view.cpp
  triangle_bvh.cpp
  picking.cpp
  selection.cpp
  gizmo.cpp
  modal_transform.cpp
  silhouette.cpp
  editor_document.cpp
  camera_controller.cpp
  energy_history.cpp
  distortion_worker.cpp
  selection_import.cpp
  stiffness_brush.cpp
  recovery.cpp
  recent_files.cpp
  file_browser.cpp
)
target_include_directories(arapedit_ui PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_ui PUBLIC arapedit_geometry arapedit_solver arapedit_session arapedit_render arapedit_live_core
  Eigen3::Eigen)
arapedit_strict_warnings(arapedit_ui)
