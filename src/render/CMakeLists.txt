# Rendering: one OpenGL 3.3 core renderer drawing mesh snapshots into whatever context is
# current. Depends on geometry only. GL entry points come from GlFunctions (never gl* symbols).

# Shaders are embedded at build time so an installed binary runs from anywhere; the list is
# explicit (no GLOB) and each file re-triggers configuration when edited.
set(ARAPEDIT_SHADER_FILES
  fullscreen.vert.glsl
  background.frag.glsl
  backdrop_copy.frag.glsl
  grid.frag.glsl
  shadow.vert.glsl
  shadow.frag.glsl
  mesh.vert.glsl
  mesh.geom.glsl
  mesh.frag.glsl
  handles.vert.glsl
  handles.frag.glsl
  region.vert.glsl
  region.frag.glsl
)
set(ARAPEDIT_EMBEDDED_SHADERS "")
foreach(shader IN LISTS ARAPEDIT_SHADER_FILES)
  set(shader_path ${PROJECT_SOURCE_DIR}/shaders/${shader})
  file(READ ${shader_path} shader_text)
  if(shader_text MATCHES "\\)arapedit_glsl\"")
    message(FATAL_ERROR "${shader_path} contains the raw-string delimiter )arapedit_glsl\"")
  endif()
  string(APPEND ARAPEDIT_EMBEDDED_SHADERS "    {\"${shader}\", R\"arapedit_glsl(${shader_text})arapedit_glsl\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${shader_path})
endforeach()
configure_file(embedded_shaders.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp @ONLY)

add_library(arapedit_render
  backdrop_cache.cpp
  camera.cpp
  color_map.cpp
  gl_error.cpp
  gl_functions.cpp
  ground_grid.cpp
  mesh_buffers.cpp
  offscreen_target.cpp
  png_io.cpp
  renderer.cpp
  scalar_range.cpp
  shader_program.cpp
  shader_sources.cpp
  headless_renderer.cpp
  context/osmesa_context.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp
)
target_include_directories(arapedit_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(arapedit_render PUBLIC arapedit_geometry PRIVATE arapedit_osmesa arapedit_stb)
# Fine-grained glGetError/KHR_debug checks in debug builds (or on request in any build).
option(ARAPEDIT_GL_CHECKS "Check GL errors after every group of calls (default: Debug builds)" OFF)
target_compile_definitions(arapedit_render PUBLIC
  $<$<OR:$<CONFIG:Debug>,$<BOOL:${ARAPEDIT_GL_CHECKS}>>:ARAPEDIT_GL_DEBUG>)
arapedit_strict_warnings(arapedit_render)

# The window context is the only GLFW code; built with the editor only. It is compiled into
# arapedit_render (the renderer itself never calls GLFW); arapedit_render_glfw names the
# dependency for targets that create windows.
if(ARAPEDIT_BUILD_GUI)
  target_sources(arapedit_render PRIVATE context/glfw_context.cpp)
  target_link_libraries(arapedit_render PRIVATE glfw)
  target_compile_definitions(arapedit_render PUBLIC ARAPEDIT_HAS_GLFW_CONTEXT)
  add_library(arapedit_render_glfw INTERFACE)
  target_link_libraries(arapedit_render_glfw INTERFACE arapedit_render glfw)
endif()
