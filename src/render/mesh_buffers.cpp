#include "render/mesh_buffers.h"

#include <algorithm>
#include <string>
#include <vector>

#include "geometry/errors.h"
#include "render/gl_error.h"

namespace arapedit {
namespace {
enum Attribute : GLuint { kPosition = 0, kNormal = 1, kScalar = 2, kHandleColor = 3, kHandleRadius = 4 };

std::vector<std::uint32_t> row_major_indices(const Eigen::MatrixX3i& F, int num_vertices) {
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= num_vertices))
    throw InvalidInputError("MeshBuffers: a face index is outside [0, " + std::to_string(num_vertices) + ")");
  std::vector<std::uint32_t> indices(static_cast<std::size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) indices[static_cast<std::size_t>(3 * f + c)] = static_cast<std::uint32_t>(F(f, c));
  return indices;
}
}

MeshBuffers::MeshBuffers(const GlFunctions& gl) : gl_(gl) {
  GLuint vaos[2];
  gl_.GenVertexArrays(2, vaos);
  triangle_vao_ = vaos[0];
  handle_vao_ = vaos[1];
  GLuint buffers[10];
  gl_.GenBuffers(10, buffers);
  position_vbo_ = buffers[0];
  normal_vbo_ = buffers[1];
  scalar_vbo_ = buffers[2];
  handle_color_vbo_ = buffers[3];
  handle_radius_vbo_ = buffers[4];
  triangle_ebo_ = buffers[5];
  handle_ebo_ = buffers[6];
  simplified_ebo_ = buffers[7];
  region_ebo_ = buffers[8];
  simplified_region_ebo_ = buffers[9];

  // Attribute pointers are set once; later glBufferData calls keep them valid.
  auto attribute = [&](GLuint index, GLuint buffer, GLint size, GLenum type, GLboolean normalized) {
    gl_.BindBuffer(GL_ARRAY_BUFFER, buffer);
    gl_.VertexAttribPointer(index, size, type, normalized, 0, nullptr);
  };
  gl_.BindVertexArray(triangle_vao_);
  attribute(kPosition, position_vbo_, 3, GL_FLOAT, GL_FALSE);
  gl_.EnableVertexAttribArray(kPosition);
  attribute(kNormal, normal_vbo_, 3, GL_FLOAT, GL_FALSE);
  gl_.EnableVertexAttribArray(kNormal);
  attribute(kScalar, scalar_vbo_, 1, GL_FLOAT, GL_FALSE);  // enabled with the first scalars
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, triangle_ebo_);

  gl_.BindVertexArray(handle_vao_);
  attribute(kPosition, position_vbo_, 3, GL_FLOAT, GL_FALSE);
  gl_.EnableVertexAttribArray(kPosition);
  attribute(kHandleColor, handle_color_vbo_, 4, GL_UNSIGNED_BYTE, GL_TRUE);
  gl_.EnableVertexAttribArray(kHandleColor);
  attribute(kHandleRadius, handle_radius_vbo_, 1, GL_FLOAT, GL_FALSE);
  gl_.EnableVertexAttribArray(kHandleRadius);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, handle_ebo_);
  gl_.BindVertexArray(0);
  gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
  try {
    ARAPEDIT_GL_CHECK_ALWAYS(gl_, "MeshBuffers: creating vertex arrays and buffers");
  } catch (...) {
    delete_objects();  // the destructor does not run for a constructor that throws
    throw;
  }
}

MeshBuffers::~MeshBuffers() { delete_objects(); }

void MeshBuffers::delete_objects() {
  const GLuint buffers[10] = {position_vbo_, normal_vbo_, scalar_vbo_, handle_color_vbo_, handle_radius_vbo_,
                              triangle_ebo_, handle_ebo_, simplified_ebo_, region_ebo_, simplified_region_ebo_};
  gl_.DeleteBuffers(10, buffers);
  const GLuint vaos[2] = {triangle_vao_, handle_vao_};
  gl_.DeleteVertexArrays(2, vaos);
}

void MeshBuffers::allocate(GLenum target, GLuint buffer, std::size_t bytes, const void* data) {
  gl_.BindBuffer(target, buffer);
  gl_.BufferData(target, static_cast<GLsizeiptr>(bytes), data, GL_DYNAMIC_DRAW);
  ++stats_.allocations;
  if (data != nullptr) stats_.bytes_uploaded += static_cast<long long>(bytes);
}

void MeshBuffers::sub_upload(GLenum target, GLuint buffer, std::size_t offset, std::size_t bytes,
                             const void* data) {
  if (bytes == 0) return;
  gl_.BindBuffer(target, buffer);
  gl_.BufferSubData(target, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
  ++stats_.sub_uploads;
  stats_.bytes_uploaded += static_cast<long long>(bytes);
}

void MeshBuffers::set_topology(const Eigen::MatrixX3i& F, int num_vertices) {
  if (num_vertices < 0) throw InvalidInputError("MeshBuffers: negative vertex count");
  const std::vector<std::uint32_t> indices = row_major_indices(F, num_vertices);  // validates
  if (num_vertices != num_vertices_ || num_triangles_ == 0) {
    const auto bytes = static_cast<std::size_t>(num_vertices) * 3 * sizeof(float);
    allocate(GL_ARRAY_BUFFER, position_vbo_, bytes, nullptr);
    allocate(GL_ARRAY_BUFFER, normal_vbo_, bytes, nullptr);
    // Per-vertex extras are sized lazily for the new count.
    scalar_allocated_ = false;
    handle_attributes_allocated_ = false;
    disable_scalars();
  }
  num_vertices_ = num_vertices;
  num_handles_ = 0;
  num_simplified_triangles_ = 0;
  num_region_triangles_ = num_simplified_region_triangles_ = 0;
  gl_.BindVertexArray(triangle_vao_);  // the element binding is VAO state
  allocate(GL_ELEMENT_ARRAY_BUFFER, triangle_ebo_, indices.size() * sizeof(std::uint32_t), indices.data());
  gl_.BindVertexArray(0);
  num_triangles_ = static_cast<int>(F.rows());
  ARAPEDIT_GL_CHECK_ALWAYS(gl_, "MeshBuffers::set_topology");
}

void MeshBuffers::set_simplified_topology(const Eigen::MatrixX3i& F) {
  const std::vector<std::uint32_t> indices = row_major_indices(F, num_vertices_);
  // The element binding is VAO state: bound for the upload, then the full list is restored;
  // draw_triangles(true) swaps them the same way for its one draw.
  gl_.BindVertexArray(triangle_vao_);
  allocate(GL_ELEMENT_ARRAY_BUFFER, simplified_ebo_, indices.size() * sizeof(std::uint32_t), indices.data());
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, triangle_ebo_);
  gl_.BindVertexArray(0);
  num_simplified_triangles_ = static_cast<int>(F.rows());
  ARAPEDIT_GL_CHECK_ALWAYS(gl_, "MeshBuffers::set_simplified_topology");
}

void MeshBuffers::upload_positions_and_normals(std::span<const float> positions, std::span<const float> normals) {
  const auto floats = static_cast<std::size_t>(num_vertices_) * 3;
  if (positions.size() < floats || normals.size() < floats)
    throw InvalidInputError("MeshBuffers: " + std::to_string(num_vertices_) + " vertices need " +
                            std::to_string(floats) + " floats of positions and normals");
  sub_upload(GL_ARRAY_BUFFER, position_vbo_, 0, floats * sizeof(float), positions.data());
  sub_upload(GL_ARRAY_BUFFER, normal_vbo_, 0, floats * sizeof(float), normals.data());
  ARAPEDIT_GL_CHECK(gl_, "MeshBuffers::upload_positions_and_normals");
}

void MeshBuffers::upload_scalars(std::span<const float> scalars) {
  const auto count = static_cast<std::size_t>(num_vertices_);
  if (scalars.size() < count)
    throw InvalidInputError("MeshBuffers: scalar field has " + std::to_string(scalars.size()) + " values for " +
                            std::to_string(count) + " vertices");
  if (!scalar_allocated_) {
    allocate(GL_ARRAY_BUFFER, scalar_vbo_, count * sizeof(float), scalars.data());
    scalar_allocated_ = true;
  } else {
    sub_upload(GL_ARRAY_BUFFER, scalar_vbo_, 0, count * sizeof(float), scalars.data());
  }
  if (!scalars_enabled_) {
    gl_.BindVertexArray(triangle_vao_);
    gl_.EnableVertexAttribArray(kScalar);
    gl_.BindVertexArray(0);
    scalars_enabled_ = true;
  }
  ARAPEDIT_GL_CHECK(gl_, "MeshBuffers::upload_scalars");
}

void MeshBuffers::disable_scalars() {
  if (!scalars_enabled_) return;
  gl_.BindVertexArray(triangle_vao_);
  gl_.DisableVertexAttribArray(kScalar);
  gl_.BindVertexArray(0);
  scalars_enabled_ = false;
}

void MeshBuffers::upload_regions(std::span<const std::uint32_t> full, std::span<const std::uint32_t> simplified) {
  const auto nv = static_cast<std::uint32_t>(num_vertices_);
  for (const auto* list : {&full, &simplified}) {
    if (list->size() % 3 != 0) throw InvalidInputError("MeshBuffers: a region list is not made of triangles");
    for (std::uint32_t v : *list)
      if (v >= nv) throw InvalidInputError("MeshBuffers: region vertex " + std::to_string(v) + " is out of range");
  }
  // Element buffers are bound through a VAO; the handle VAO's own list is put back after.
  gl_.BindVertexArray(handle_vao_);
  allocate(GL_ELEMENT_ARRAY_BUFFER, region_ebo_, full.size() * sizeof(std::uint32_t), full.data());
  allocate(GL_ELEMENT_ARRAY_BUFFER, simplified_region_ebo_, simplified.size() * sizeof(std::uint32_t),
           simplified.data());
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, handle_ebo_);
  gl_.BindVertexArray(0);
  num_region_triangles_ = static_cast<int>(full.size() / 3);
  num_simplified_region_triangles_ = static_cast<int>(simplified.size() / 3);
  ARAPEDIT_GL_CHECK(gl_, "MeshBuffers::upload_regions");
}

void MeshBuffers::upload_handles(std::span<const std::uint8_t> colors_rgba, std::span<const float> radii, int first,
                                 int count, std::span<const std::uint32_t> handle_vertices) {
  const auto nv = static_cast<std::size_t>(num_vertices_);
  if (colors_rgba.size() < 4 * nv || radii.size() < nv || first < 0 || count < 0 ||
      static_cast<std::size_t>(first) + static_cast<std::size_t>(count) > nv)
    throw InvalidInputError("MeshBuffers: handle attribute arrays do not match the vertex count");
  for (std::uint32_t v : handle_vertices)
    if (v >= nv) throw InvalidInputError("MeshBuffers: handle vertex " + std::to_string(v) + " is out of range");
  if (!handle_attributes_allocated_) {
    // First use after a topology change: upload the whole arrays once.
    allocate(GL_ARRAY_BUFFER, handle_color_vbo_, 4 * nv, colors_rgba.data());
    allocate(GL_ARRAY_BUFFER, handle_radius_vbo_, nv * sizeof(float), radii.data());
    handle_attributes_allocated_ = true;
  } else if (count > 0) {
    const auto f = static_cast<std::size_t>(first), c = static_cast<std::size_t>(count);
    sub_upload(GL_ARRAY_BUFFER, handle_color_vbo_, 4 * f, 4 * c, colors_rgba.data() + 4 * f);
    sub_upload(GL_ARRAY_BUFFER, handle_radius_vbo_, f * sizeof(float), c * sizeof(float), radii.data() + f);
  }
  gl_.BindVertexArray(handle_vao_);
  const auto k = static_cast<int>(handle_vertices.size());
  if (k > handle_capacity_) {
    handle_capacity_ = std::max(k, 2 * handle_capacity_);
    allocate(GL_ELEMENT_ARRAY_BUFFER, handle_ebo_, static_cast<std::size_t>(handle_capacity_) * sizeof(std::uint32_t),
             nullptr);
  }
  sub_upload(GL_ELEMENT_ARRAY_BUFFER, handle_ebo_, 0, handle_vertices.size() * sizeof(std::uint32_t),
             handle_vertices.data());
  gl_.BindVertexArray(0);
  num_handles_ = k;
  ARAPEDIT_GL_CHECK(gl_, "MeshBuffers::upload_handles");
}

void MeshBuffers::draw_triangles(bool simplified) const {
  if (num_triangles_ == 0) return;
  gl_.BindVertexArray(triangle_vao_);
  if (simplified && num_simplified_triangles_ > 0) {
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, simplified_ebo_);
    gl_.DrawElements(GL_TRIANGLES, 3 * num_simplified_triangles_, GL_UNSIGNED_INT, nullptr);
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, triangle_ebo_);
  } else {
    gl_.DrawElements(GL_TRIANGLES, 3 * num_triangles_, GL_UNSIGNED_INT, nullptr);
  }
  gl_.BindVertexArray(0);
}

void MeshBuffers::draw_regions(bool simplified) const {
  const int triangles = num_region_triangles(simplified);  // picks the list as draw_triangles does
  if (triangles == 0) return;
  const bool coarse = simplified && num_simplified_triangles_ > 0;
  gl_.BindVertexArray(handle_vao_);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, coarse ? simplified_region_ebo_ : region_ebo_);
  gl_.DrawElements(GL_TRIANGLES, 3 * triangles, GL_UNSIGNED_INT, nullptr);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, handle_ebo_);
  gl_.BindVertexArray(0);
}

void MeshBuffers::draw_handles() const {
  if (num_handles_ == 0) return;
  gl_.BindVertexArray(handle_vao_);
  gl_.DrawElements(GL_POINTS, num_handles_, GL_UNSIGNED_INT, nullptr);
  gl_.BindVertexArray(0);
}

}  // namespace arapedit
