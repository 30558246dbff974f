# The interactive editor: the ImGui loop, panels, viewport input and overlays on top of the
# GL-free editor logic in src/ui. Linked into the single `arapedit` executable.
add_library(arapedit_editor_app STATIC
  run_editor.cpp
  ui_font.cpp
  quick_input_events.cpp
  editor_app.cpp
  editor_panels.cpp
  editor_viewport.cpp
  editor_color_view.cpp
  editor_loading.cpp
  background_open.cpp
  scene_renderer.cpp
)
target_include_directories(arapedit_editor_app PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_editor_app
  PUBLIC arapedit_ui arapedit_render arapedit_render_glfw arapedit_live arapedit_session arapedit_geometry
  PRIVATE arapedit_imgui glfw nlohmann_json::nlohmann_json)
target_compile_definitions(arapedit_editor_app PRIVATE
  ARAPEDIT_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  GLFW_INCLUDE_NONE)  # GL types come from glcorearb.h via render/gl_functions.h
arapedit_strict_warnings(arapedit_editor_app)

target_link_libraries(arapedit PRIVATE arapedit_editor_app)
target_compile_definitions(arapedit PRIVATE ARAPEDIT_HAS_EDITOR)
