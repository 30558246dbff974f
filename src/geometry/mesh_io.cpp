#include "geometry/mesh_io.h"


#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/file_names.h"
#include "geometry/file_reading.h"
#include "geometry/mesh_io_common.h"
#include "geometry/mesh_validation.h"
#include "geometry/obj_io.h"
#include "geometry/off_io.h"
#include "geometry/ply_io.h"

namespace arapedit {
namespace {

enum class Format { obj, off, ply };

Format format_of(const std::filesystem::path& path) {
  const std::string ext = lower_case_extension(path);
  if (ext == ".obj") return Format::obj;
  if (ext == ".off") return Format::off;
  if (ext == ".ply") return Format::ply;
  std::string supported;
  for (const auto& e : supported_mesh_extensions()) supported += (supported.empty() ? "" : ", ") + e;
  throw InvalidInputError(path.string() + ": unknown mesh format '" +
                          mesh_io_detail::printable(ext.empty() ? "(no extension)" : ext) +
                          "' (supported: " + supported + ")");
}

// The text of each format (a binary PLY's data follows its header) holds no NUL byte.
void refuse_nul_bytes_of(Format format, std::string_view data, const std::string& name) {
  switch (format) {
    case Format::obj: return refuse_nul_bytes(data, name, "an OBJ text file");
    case Format::off: return refuse_nul_bytes(data, name, "an OFF text file");
    case Format::ply: return refuse_nul_bytes(data.substr(0, data.find("end_header")), name, "a PLY header");
  }
}

}  // namespace


void check_mesh_output_path(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IOError(path.string() + ": is a directory");
  (void)format_of(path);
  check_atomic_write_target(path);
}

std::vector<std::string> what_write_mesh_drops(const std::filesystem::path& path, const Mesh& mesh) {
  const Format format = format_of(path);
  const bool uvs = mesh.UV.rows() > 0 && mesh.F_uv.rows() == mesh.F.rows();
  const bool normals = mesh.N.rows() > 0 && mesh.F_normal.rows() == mesh.F.rows();
  std::vector<std::string> dropped;
  if (format == Format::off) {  // write_off writes OFF or COFF, never NOFF or STOFF
    if (uvs) dropped.push_back("texture coordinates (the OFF writer keeps none)");
    if (normals) dropped.push_back("normals (the OFF writer keeps none)");
  } else if (format == Format::ply) {
    if (uvs && !mesh_io_detail::indexed_by_vertex(mesh, mesh.UV, mesh.F_uv))
      dropped.push_back("per-corner texture coordinates (PLY keeps one per vertex)");
    if (normals && !mesh_io_detail::indexed_by_vertex(mesh, mesh.N, mesh.F_normal))
      dropped.push_back("per-corner normals (PLY keeps one per vertex)");
  }
  return dropped;
}

const std::vector<std::string>& supported_mesh_extensions() {
  static const std::vector<std::string> extensions = {".obj", ".off", ".ply"};
  return extensions;
}

Mesh read_mesh(const std::filesystem::path& path, MeshReadReport* report) {
  const Format format = format_of(path);  // an unknown extension is reported before the file is even opened
  // Junk is refused from its first bytes, before a huge file is read whole. (A binary PLY's data
  // follows its header: only the header is text.)
  const auto check_start = [&](std::string_view head) { refuse_nul_bytes_of(format, head, path.string()); };
  return read_mesh_from_buffer(read_regular_file(path, check_start), path, report);
}

Mesh read_mesh_from_buffer(std::string data, const std::filesystem::path& name_path, MeshReadReport* report) {
  const Format format = format_of(name_path);
  const std::string name = name_path.string();
  // A UTF-8 byte-order mark (Windows editors add one) would hide the first keyword.
  if (data.size() >= 3 && data.compare(0, 3, "\xEF\xBB\xBF") == 0) data.erase(0, 3);
  refuse_nul_bytes_of(format, data, name);
  switch (format) {
    case Format::obj: return mesh_io_detail::read_obj(name, data, report);
    case Format::off: return mesh_io_detail::read_off(name, data, report);
    case Format::ply: return mesh_io_detail::read_ply(name, data, report);
  }
  throw InvalidInputError(name + ": unknown mesh format");  // unreachable
}

void write_mesh(const std::filesystem::path& path, const Mesh& mesh) {
  const Format format = format_of(path);
  const std::string name = path.string();
  // Refuse to write a file we could not read back (empty, NaN, indices out of range).
  if (mesh.V.rows() == 0 || mesh.F.rows() == 0)
    throw InvalidInputError(name + ": refusing to write an empty mesh (" +
                            std::to_string(mesh.V.rows()) + " vertices, " +
                            std::to_string(mesh.F.rows()) + " faces)");
  try {
    validate_mesh(mesh);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(name + ": refusing to write an invalid mesh: " + e.what());
  }
  write_file_atomically(path, [&](std::FILE* f) {
    switch (format) {
      case Format::obj: mesh_io_detail::write_obj(f, mesh, name); break;
      case Format::off: mesh_io_detail::write_off(f, mesh, name); break;
      case Format::ply: mesh_io_detail::write_ply(f, mesh, name); break;
    }
  });
}

}  // namespace arapedit
