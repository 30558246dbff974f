#pragma once
// SceneRenderer: the editor's window onto the shared Renderer — mesh upload, per-frame position
// updates, vertex markers (anchors, movable handles, selection, hover), drawing into the window
// and off-screen screenshots. Only scene_renderer.cpp includes the renderer's headers, which
// keeps the GL side in one file and its names away from the session layer's.
// Thread-safety: GL thread only (the thread whose context is current).
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "render/camera.h"
#include "render/color_map.h"
#include "render/image.h"

namespace arapedit {
class GlFunctions;
}

namespace arapedit::editor {

enum class MarkerKind { anchor, movable, selected, hovered };
struct Marker {
  int vertex = 0;
  MarkerKind kind = MarkerKind::selected;
  /// A group's own colour (its swatch in the Groups panel); none: the kind's colour.
  std::optional<std::array<float, 3>> color;
};

/// What the View panel controls.
struct SceneStyle {
  bool flat_shading = false;
  bool wireframe = false;
  bool show_handles = true;
  bool ground_grid = true;
  bool show_scalar_field = false;  ///< the colour view (distortion, stiffness) set below
  ColorMap color_map = ColorMap::sequential;
  float pixel_ratio = 1.0f;
  bool simplified_surface = false;  ///< draw the list given to set_simplified_faces (while dragging)
  /// Framebuffer pixels (x, y, width, height; origin bottom-left) the scene is drawn into; the
  /// rest is under opaque panels and left alone. Unset: everything.
  std::optional<std::array<int, 4>> visible_region;
};

class SceneRenderer {
 public:
  /// \throw GLError if the shaders do not compile (a context must be current).
  explicit SceneRenderer(const GlFunctions& gl);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  void set_mesh(const Mesh& mesh);
  /// #V×3 positions of the mesh last set. \throw InvalidInputError for a wrong size.
  void update_positions(const Eigen::MatrixX3d& V);
  /// Packed float positions and unit normals, 3·#V each (a live frame's): nothing recomputed.
  /// \throw InvalidInputError for wrong sizes or non-finite positions.
  void update_packed(const std::vector<float>& positions, const std::vector<float>& normals);
  /// The coarse triangle list over the current mesh's vertices drawn while dragging (empty: none).
  /// set_mesh drops it. \throw InvalidInputError for indices out of range.
  void set_simplified_faces(const Eigen::MatrixX3i& F);
  [[nodiscard]] int num_simplified_faces() const;
  /// Replaces the markers (a vertex listed twice keeps its last kind).
  void set_markers(const std::vector<Marker>& markers);
  /// Per-vertex values (#V) for the colour view, `low` → first colour, `high` → last.
  /// \throw InvalidInputError for a wrong size.
  void set_scalar_field(const Eigen::VectorXd& values, double low, double high);
  void clear_scalar_field();
  /// Draws into the bound (window) framebuffer, viewport (0, 0, width, height).
  void draw(const OrbitCamera& camera, int width, int height, const SceneStyle& style);
  /// Clears the window when there is no mesh.
  void clear(int width, int height);
  /// Renders the scene (no UI) off screen. \throw GLError, InvalidInputError.
  Image render_image(const OrbitCamera& camera, int width, int height, const SceneStyle& style);

  [[nodiscard]] bool has_mesh() const { return has_mesh_; }
  [[nodiscard]] double last_update_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool has_mesh_ = false;
};

}  // namespace arapedit::editor
