#include "geometry/mesh_io_common.h"

#include "geometry/errors.h"

namespace arapedit::mesh_io_detail {

void fail(const std::string& file, std::size_t line, const std::string& what) {
  if (line == 0) throw InvalidInputError(file + ": " + what);
  throw InvalidInputError(file + ":" + std::to_string(line) + ": " + what);
}

bool LineCursor::next(std::string_view& line) {
  if (p_ >= end_) return false;
  const char* start = p_;
  while (p_ < end_ && *p_ != '\n' && *p_ != '\r') ++p_;
  line = std::string_view(start, static_cast<std::size_t>(p_ - start));
  if (p_ < end_) {
    if (*p_ == '\r' && p_ + 1 < end_ && p_[1] == '\n') ++p_;
    ++p_;
  }
  ++line_;
  return true;
}

bool is_blank(std::string_view line) {
  for (char c : line)
    if (!is_space(c) && c != '\n') return false;
  return true;
}

void MeshBuilder::add_polygon(const int* v, const int* uv, const int* n, std::size_t count) {
  if (count > 3) ++polygons_triangulated;
  for (std::size_t k = 1; k + 1 < count; ++k) {
    tris.insert(tris.end(), {v[0], v[k], v[k + 1]});
    if (uv) tri_uv.insert(tri_uv.end(), {uv[0], uv[k], uv[k + 1]});
    if (n) tri_normal.insert(tri_normal.end(), {n[0], n[k], n[k + 1]});
  }
}

namespace {
std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}
}  // namespace

Mesh MeshBuilder::build(const std::string& file, MeshReadReport* report) {
  const std::size_t nv = positions.size() / 3;
  if (nv == 0) fail(file, 0, "no vertices: the file describes an empty mesh");
  std::size_t nt = tris.size() / 3;
  if (nt == 0) fail(file, 0, "no faces: the file has vertices but no triangles or polygons");
  const bool keep_uv = tri_uv.size() == tris.size() && !uvs.empty();
  const bool keep_n = tri_normal.size() == tris.size() && !normals.empty();

  // Drop triangles with a repeated index, compacting in place (file order is kept).
  std::size_t kept = 0, dropped = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    int a = tris[3 * t], b = tris[3 * t + 1], c = tris[3 * t + 2];
    if (a == b || b == c || a == c) {
      ++dropped;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      tris[3 * kept + k] = tris[3 * t + k];
      if (keep_uv) tri_uv[3 * kept + k] = tri_uv[3 * t + k];
      if (keep_n) tri_normal[3 * kept + k] = tri_normal[3 * t + k];
    }
    ++kept;
  }
  if (kept == 0)
    fail(file, 0, "no faces: all " + plural(nt, "triangle has", "triangles have") +
                      " a repeated vertex index (degenerate)");
  nt = kept;

  Mesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(nv), 3);
  for (std::size_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) mesh.V(static_cast<Eigen::Index>(i), k) = positions[3 * i + k];
  mesh.F.resize(static_cast<Eigen::Index>(nt), 3);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) mesh.F(static_cast<Eigen::Index>(t), k) = tris[3 * t + k];
  if (colors.size() == positions.size()) {
    mesh.vertex_colors.resize(static_cast<Eigen::Index>(nv), 3);
    for (std::size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k)
        mesh.vertex_colors(static_cast<Eigen::Index>(i), k) = colors[3 * i + k];
  }
  if (keep_uv) {
    const std::size_t nuv = uvs.size() / 2;
    mesh.UV.resize(static_cast<Eigen::Index>(nuv), 2);
    for (std::size_t i = 0; i < nuv; ++i)
      for (int k = 0; k < 2; ++k) mesh.UV(static_cast<Eigen::Index>(i), k) = uvs[2 * i + k];
    mesh.F_uv.resize(static_cast<Eigen::Index>(nt), 3);
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) mesh.F_uv(static_cast<Eigen::Index>(t), k) = tri_uv[3 * t + k];
  }
  if (keep_n) {
    const std::size_t nn = normals.size() / 3;
    mesh.N.resize(static_cast<Eigen::Index>(nn), 3);
    for (std::size_t i = 0; i < nn; ++i)
      for (int k = 0; k < 3; ++k) mesh.N(static_cast<Eigen::Index>(i), k) = normals[3 * i + k];
    mesh.F_normal.resize(static_cast<Eigen::Index>(nt), 3);
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        mesh.F_normal(static_cast<Eigen::Index>(t), k) = tri_normal[3 * t + k];
  }

  if (report) {
    auto& w = report->warnings;
    w.insert(w.end(), warnings.begin(), warnings.end());
    if (polygons_triangulated > 0)
      w.push_back("triangulated " + plural(polygons_triangulated, "polygon", "polygons") +
                  " with more than 3 vertices (fan from the first corner)");
    if (dropped > 0)
      w.push_back("dropped " + plural(dropped, "degenerate triangle", "degenerate triangles") +
                  " with a repeated vertex index");
    std::vector<char> used(nv, 0);
    for (std::size_t i = 0; i < 3 * nt; ++i) used[static_cast<std::size_t>(tris[i])] = 1;
    std::size_t unreferenced = 0;
    for (char u : used) unreferenced += u ? 0 : 1;
    if (unreferenced > 0)
      w.push_back(plural(unreferenced, "unreferenced vertex", "unreferenced vertices") +
                  " (in no triangle: each stays where it is unless a constraint moves it)");
  }
  return mesh;
}

void flush_chunk(std::FILE* f, std::string& out, const std::string& file, bool force) {
  if (!force && out.size() < (1u << 20)) return;
  if (!out.empty() && std::fwrite(out.data(), 1, out.size(), f) != out.size()) {
    int err = errno;
    throw IOError(file + ": write failed: " + std::strerror(err ? err : EIO));
  }
  out.clear();
}

}  // namespace arapedit::mesh_io_detail
