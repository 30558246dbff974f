#pragma once
// MeshBuffers: the GPU copy of one mesh — vertex array objects and the vertex/index buffers —
// with counters of every allocation and upload, so tests can prove the interactive path
// (new positions every solver frame) re-uploads positions and normals only and never
// reallocates while the vertex count is unchanged.
//
// Vertex attributes: 0 position (vec3), 1 normal (vec3), 2 scalar (float, optional),
// 3 handle colour (RGBA8 normalised), 4 handle radius in pixels (float). The triangle VAO
// uses 0–2; the handle VAO draws GL_POINTS through an index list of handle vertices and shares
// the position buffer (so moving the mesh moves its handles with no extra upload), and draws
// the handle regions' triangles (a list for the full mesh and one for the simplified) with the
// same attributes.
// \throw GLError (debug builds) naming the failing upload.
// Thread-safety: GL thread only.
#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "render/gl_functions.h"

namespace arapedit {

class MeshBuffers {
 public:
  /// Counts of GL buffer work since construction.
  struct Stats {
    long long allocations = 0;   ///< glBufferData calls (storage (re)allocations)
    long long sub_uploads = 0;   ///< glBufferSubData calls
    long long bytes_uploaded = 0;
  };

  explicit MeshBuffers(const GlFunctions& gl);
  ~MeshBuffers();
  MeshBuffers(const MeshBuffers&) = delete;
  MeshBuffers& operator=(const MeshBuffers&) = delete;

  /// New connectivity: uploads F (indices must be in [0, num_vertices)) and sizes the vertex
  /// buffers for `num_vertices`. Vertex buffers are reallocated only if the count changed.
  void set_topology(const Eigen::MatrixX3i& F, int num_vertices);
  /// A second, coarser triangle list over the same vertices (e.g. simplify_by_vertex_removal's),
  /// drawn by draw_triangles(true) with the same position/normal/scalar buffers, so it follows
  /// every upload for free. Empty F removes it; set_topology removes it too.
  void set_simplified_topology(const Eigen::MatrixX3i& F);
  /// 3·#V floats each; glBufferSubData into the existing storage.
  void upload_positions_and_normals(std::span<const float> positions, std::span<const float> normals);
  /// #V floats; the buffer is allocated on first use, then updated in place.
  void upload_scalars(std::span<const float> scalars);
  void disable_scalars();
  /// Replaces the handle regions' triangle lists (3 vertex indices each) over the full and the
  /// simplified topology; their colours are the handle colours upload_handles writes.
  void upload_regions(std::span<const std::uint32_t> full, std::span<const std::uint32_t> simplified);
  /// Writes handle colour/radius for vertices [first, first + count) from full #V-sized
  /// arrays (RGBA8 and floats), and replaces the list of handle vertices drawn.
  void upload_handles(std::span<const std::uint8_t> colors_rgba, std::span<const float> radii, int first,
                      int count, std::span<const std::uint32_t> handle_vertices);

  /// The simplified list when asked for and present, else the full one.
  void draw_triangles(bool simplified = false) const;
  void draw_handles() const;
  /// The region list of the topology draw_triangles(simplified) would draw.
  void draw_regions(bool simplified = false) const;

  [[nodiscard]] int num_vertices() const { return num_vertices_; }
  [[nodiscard]] int num_triangles() const { return num_triangles_; }
  [[nodiscard]] int num_simplified_triangles() const { return num_simplified_triangles_; }
  [[nodiscard]] int num_handles() const { return num_handles_; }
  [[nodiscard]] int num_region_triangles(bool simplified = false) const {
    return simplified && num_simplified_triangles_ > 0 ? num_simplified_region_triangles_ : num_region_triangles_;
  }
  [[nodiscard]] const Stats& stats() const { return stats_; }

 private:
  void delete_objects();
  void allocate(GLenum target, GLuint buffer, std::size_t bytes, const void* data);
  void sub_upload(GLenum target, GLuint buffer, std::size_t offset, std::size_t bytes, const void* data);

  const GlFunctions& gl_;
  GLuint triangle_vao_ = 0, handle_vao_ = 0;
  GLuint position_vbo_ = 0, normal_vbo_ = 0, scalar_vbo_ = 0, handle_color_vbo_ = 0, handle_radius_vbo_ = 0;
  GLuint region_ebo_ = 0, simplified_region_ebo_ = 0;
  GLuint triangle_ebo_ = 0, simplified_ebo_ = 0, handle_ebo_ = 0;
  int num_vertices_ = 0, num_triangles_ = 0, num_simplified_triangles_ = 0, num_handles_ = 0;
  int handle_capacity_ = 0;
  int num_region_triangles_ = 0, num_simplified_region_triangles_ = 0;
  bool scalar_allocated_ = false, handle_attributes_allocated_ = false, scalars_enabled_ = false;
  Stats stats_;
};

}  // namespace arapedit
