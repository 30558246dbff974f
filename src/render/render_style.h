#pragma once
// RenderStyle: what a frame shows and how — shading mode, overlays, colours. Plain data; the
// renderer reads it every draw, so changing it costs nothing (no uploads, no recompiles).
// Colours are sRGB in [0, 1]. Lengths are in pixels at pixel_ratio 1.
// Thread-safety: a plain value type.
#include <optional>

#include "render/color_map.h"

namespace arapedit {

/// What a handle vertex is, for its colour and size.
enum class MarkerRole {
  anchor,    ///< fixed in place
  movable,   ///< part of a handle group the user drags
  selected,  ///< in the current selection
  hovered,   ///< under the mouse
};

struct HandleStyle {
  Rgb anchor = {0.93f, 0.33f, 0.29f};
  Rgb movable = {0.22f, 0.62f, 0.96f};
  Rgb selected = {1.00f, 0.78f, 0.20f};
  Rgb hovered = {1.00f, 1.00f, 1.00f};
  float radius = 4.5f;           ///< pixels, anchors and movable vertices
  float emphasized_radius = 6.5f;///< pixels, selected and hovered vertices
  float occluded_opacity = 0.3f; ///< handles behind the surface show faintly (0 hides them)
  /// Triangles all of whose corners share a role take its colour (multiplied into the surface,
  /// tint_strength of the way). A role with more vertices than this draws no discs on them: that
  /// many overlap into one blob anyway, and a software rasteriser pays ~1 µs a disc (all 692k
  /// vertices selected: 1 fps against 8).
  int max_discs_per_role = 4096;
  float tint_strength = 0.75f;
  bool operator==(const HandleStyle&) const = default;
};

/// A rectangle of the viewport in pixels, GL convention (origin bottom-left).
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool operator==(const PixelRect&) const = default;
};

struct RenderStyle {
  bool flat_shading = false;
  bool wireframe = false;
  float wireframe_width = 1.2f;
  Rgb wireframe_color = {0.10f, 0.12f, 0.16f};
  float wireframe_opacity = 0.55f;

  bool show_handles = true;
  HandleStyle handles;

  bool show_scalar_field = true;  ///< when the renderer has one
  ColorMap color_map = ColorMap::sequential;

  Rgb surface_color = {0.80f, 0.77f, 0.72f};  ///< front faces: warm light clay
  Rgb back_color = {0.62f, 0.36f, 0.33f};     ///< back faces: muted brick, clearly "inside"

  bool background_gradient = true;
  Rgb background_top = {0.86f, 0.88f, 0.91f};
  Rgb background_bottom = {0.54f, 0.57f, 0.62f};

  bool ground_grid = true;  ///< grid + contact shadow under the mesh's rest bounding box
  Rgb grid_color = {0.28f, 0.30f, 0.34f};

  float pixel_ratio = 1.0f;  ///< HiDPI scale for line widths and disc radii

  /// Cull back faces when the mesh is closed and outward-oriented (none is visible from
  /// outside; from inside the mesh, or through a pose's self-intersection, it then shows no
  /// brick-red interior). Off: every back face is drawn.
  bool cull_hidden_back_faces = true;
  /// Keep the background and grid in a cache and blit them while they do not change
  /// (single-sampled targets only; the image is the same either way).
  bool cache_backdrop = true;
  /// Draw the coarse triangle list given to Renderer::set_simplified_faces, if any, instead of
  /// the full one: the interactive level of detail while the user drags (same vertices, so the
  /// pose, normals, colours and handles are the full mesh's).
  bool simplified_surface = false;
  /// Draw only this part of the viewport; outside it the framebuffer is only cleared, or left
  /// as it was (the editor's opaque side panels cover it, and llvmpipe's backdrop copy costs
  /// per pixel). Unset: the whole viewport.
  std::optional<PixelRect> visible_region;
};

}  // namespace arapedit
