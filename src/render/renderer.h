#pragma once
// Renderer: draws one mesh snapshot — surface (smooth or flat), wireframe overlay, handle
// discs, an optional per-vertex scalar colour map, background gradient and ground grid — into
// whatever framebuffer is bound in the current context (the GLFW window's or an
// OffscreenTarget on OSMesa: only context creation differs between the two).
//
// Data flow: set_mesh (new topology: allocates) → update_positions (every solver frame:
// recomputes area-weighted normals in O(F) into preallocated storage and re-uploads the
// position and normal buffers with glBufferSubData — nothing else, no allocation, no shader
// work) → draw (reads a RenderStyle; uploads nothing).
//
// Shapes: V is #V×3 positions, F is #F×3 vertex indices; scalar fields have #V values.
// \throw InvalidInputError for out-of-range indices, non-finite positions, a changed vertex
// count in update_positions, bad viewport sizes; GLError for shader or GL failures.
// Thread-safety: GL thread only; `gl` must outlive the renderer.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "render/backdrop_cache.h"
#include "render/camera.h"
#include "render/gl_functions.h"
#include "render/mesh_buffers.h"
#include "render/render_style.h"
#include "render/shader_program.h"

namespace arapedit {

/// One handle vertex to draw as a disc. `color` (sRGB), when set, replaces the role's colour
/// for anchors and movable vertices (e.g. a handle group's own colour); selected and hovered
/// vertices always use the highlight colours of HandleStyle.
struct HandleMarker {
  int vertex = 0;
  MarkerRole role = MarkerRole::anchor;
  std::optional<Rgb> color;
  bool operator==(const HandleMarker&) const = default;
};

class Renderer {
 public:
  /// Compiles the shaders (a context must be current).
  explicit Renderer(const GlFunctions& gl);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// New mesh: uploads topology and positions; clears handles and the scalar field. The rest
  /// bounding box (for the ground plane) is taken from V.
  void set_mesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);
  void set_mesh(const Mesh& mesh) { set_mesh(mesh.V, mesh.F); }
  /// New positions for the same vertices (the interactive path).
  void update_positions(const Eigen::MatrixX3d& V);
  /// The same, from positions already packed as floats (x0 y0 z0 x1 …, 3·#V) and their unit
  /// vertex normals (3·#V), e.g. a live solver frame's: no conversion, no normal computation on
  /// the calling thread. \throw InvalidInputError for wrong sizes or non-finite positions.
  void update_packed(std::span<const float> positions, std::span<const float> normals);

  /// A coarser triangle list over the current mesh's vertices (see simplify_by_vertex_removal),
  /// drawn instead of the full one when RenderStyle::simplified_surface is set. It must keep the
  /// full mesh's closed/outward property for back-face culling to stay right (the simplifier's
  /// collapses do). Empty F removes it; set_mesh removes it too.
  /// \throw InvalidInputError for indices out of range.
  void set_simplified_faces(const Eigen::MatrixX3i& F);

  /// Replaces the handle markers (vertex indices in range; a vertex listed twice keeps its
  /// last role). Uploads only the range of vertices touched.
  void set_handles(std::span<const HandleMarker> markers);
  /// Per-vertex values shown through RenderStyle::color_map, mapped linearly so that `low`
  /// is the first colour and `high` the last (values outside are clamped; NaN shows as low).
  void set_scalar_field(const Eigen::VectorXd& values, double low, double high);
  void clear_scalar_field();

  /// Draws into the bound framebuffer's (0, 0, width, height) viewport. Depth test, blending
  /// and the bound program/VAO are changed; the caller draws its UI afterwards.
  void draw(const OrbitCamera& camera, int width, int height, const RenderStyle& style);

  /// Rebuilds the shader programs from shader_source (e.g. after editing files under
  /// ARAPEDIT_SHADER_DIR). On failure the old programs stay and the error propagates.
  void reload_shaders();

  [[nodiscard]] int num_vertices() const { return buffers_.num_vertices(); }
  [[nodiscard]] int num_faces() const { return buffers_.num_triangles(); }
  [[nodiscard]] int num_simplified_faces() const { return buffers_.num_simplified_triangles(); }
  [[nodiscard]] const BoundingBox& bounds() const { return bounds_; }            ///< current positions
  [[nodiscard]] const BoundingBox& rest_bounds() const { return rest_bounds_; }  ///< at set_mesh
  [[nodiscard]] const MeshBuffers::Stats& buffer_stats() const { return buffers_.stats(); }
  /// How many times the shader programs were built (1 + reloads): data updates never rebuild.
  [[nodiscard]] int shader_builds() const { return shader_builds_; }
  /// Whether the current mesh is closed and outward-oriented (back faces culled, see
  /// RenderStyle::cull_hidden_back_faces), and how often the backdrop cache was redrawn.
  [[nodiscard]] bool culls_back_faces() const { return closed_outward_; }
  [[nodiscard]] int backdrop_redraws() const { return backdrop_.redraws(); }
  /// After a draw with show_handles: handle vertices drawn as discs, and the triangles that tint
  /// the surface (all three corners of one role) on the full or the simplified topology.
  [[nodiscard]] int disc_count() const { return buffers_.num_handles(); }
  [[nodiscard]] int region_triangle_count(bool simplified = false) const {
    return buffers_.num_region_triangles(simplified);
  }
  /// Wall-clock seconds of the last update_positions: normals+packing, and the GL upload calls.
  [[nodiscard]] double last_normals_seconds() const { return last_normals_seconds_; }
  [[nodiscard]] double last_upload_seconds() const { return last_upload_seconds_; }

 private:
  struct Programs;
  void upload_positions(const Eigen::MatrixX3d& V);
  BackdropKey backdrop_key(const OrbitCamera& camera, const Eigen::Matrix4d& view_projection, int width, int height,
                           const RenderStyle& style, ShadowUniforms* shadow) const;
  void draw_backdrop(const BackdropKey& key);
  void draw_cached_backdrop();
  void draw_without_depth(GLsizei vertices, bool blend);
  void draw_background(const BackdropKey& key);
  void draw_surface(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
                    const RenderStyle& style);
  void draw_grid(const GridUniforms& grid);
  void draw_shadow(const ShadowUniforms& shadow);
  void draw_handles(const OrbitCamera& camera, const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection,
                    int height, const RenderStyle& style);
  void draw_regions(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, const RenderStyle& style);
  void apply_handle_style(const HandleStyle& style);

  const GlFunctions& gl_;
  std::unique_ptr<Programs> programs_;
  MeshBuffers buffers_;
  BackdropCache backdrop_;
  bool closed_outward_ = false;  // set_mesh: back faces can only be seen from inside
  GLuint empty_vao_ = 0;  // core profile needs a bound VAO even for buffer-less draws

  Eigen::MatrixX3i faces_, simplified_faces_;
  std::vector<float> positions_, normals_;  // sized at set_mesh, reused by every update
  BoundingBox bounds_, rest_bounds_;

  std::vector<HandleMarker> handles_;
  std::vector<std::uint8_t> handle_colors_;  // #V×4, only entries of current handles matter
  std::vector<float> handle_radii_;
  std::vector<std::uint32_t> handle_indices_;  // the vertices drawn as discs
  std::vector<std::int8_t> handle_roles_;      // #V: each marked vertex's last role, -1 elsewhere
  std::vector<std::uint32_t> marked_;          // the vertices with a role, each once
  HandleStyle applied_handle_style_;
  bool handle_style_applied_ = false;
  std::vector<float> scalars_;
  bool has_scalars_ = false;

  double last_normals_seconds_ = 0.0, last_upload_seconds_ = 0.0;
  int shader_builds_ = 1;
};

}  // namespace arapedit
