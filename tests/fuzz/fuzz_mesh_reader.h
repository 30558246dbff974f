#pragma once
// One body for the three mesh-reader fuzz targets (they differ only in the file name, whose
// extension picks the reader). An accepted mesh must pass validate_mesh and survive a write
// (to memory, in the same format) and read back with identical V and F: the writers print
// exact numbers, and the reader already dropped whatever the writer could not reproduce.
// Thread-safety: reentrant.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_support.h"
#include "geometry/mesh_io.h"
#include "geometry/mesh_validation.h"
#include "geometry/obj_io.h"
#include "geometry/off_io.h"
#include "geometry/ply_io.h"

namespace arapedit::fuzz {

enum class MeshFormat { obj, off, ply };

/// The bytes a writer produces, captured with open_memstream (no file is created).
inline std::string write_to_memory(const Mesh& mesh, MeshFormat format, const std::string& name) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* f = open_memstream(&buffer, &size);
  if (!f) bug("open_memstream failed");
  switch (format) {
    case MeshFormat::obj: mesh_io_detail::write_obj(f, mesh, name); break;
    case MeshFormat::off: mesh_io_detail::write_off(f, mesh, name); break;
    case MeshFormat::ply: mesh_io_detail::write_ply(f, mesh, name); break;
  }
  std::fclose(f);
  std::string out(buffer, size);
  std::free(buffer);
  return out;
}

inline void fuzz_mesh_reader(const std::uint8_t* data, std::size_t size, MeshFormat format, const char* name) {
  Mesh mesh;
  bool accepted = false;
  run_guarded([&] {
    MeshReadReport report;
    mesh = read_mesh_from_buffer(std::string(as_text(data, size)), name, &report);
    accepted = true;
  });
  if (!accepted) return;
  try {
    validate_mesh(mesh, name);
  } catch (const std::exception& e) {
    bug(std::string("the reader accepted a mesh validate_mesh rejects: ") + e.what());
  }
  if (mesh.V.rows() == 0 || mesh.F.rows() == 0) bug("the reader accepted an empty mesh");
  Mesh again;
  try {
    again = read_mesh_from_buffer(write_to_memory(mesh, format, name), name);
  } catch (const std::exception& e) {
    bug(std::string("a written mesh does not read back: ") + e.what());
  }
  if (again.V.rows() != mesh.V.rows() || again.F.rows() != mesh.F.rows() || again.V != mesh.V || again.F != mesh.F)
    bug("write -> read changed V or F (" + std::to_string(mesh.V.rows()) + "x" + std::to_string(mesh.F.rows()) +
        " became " + std::to_string(again.V.rows()) + "x" + std::to_string(again.F.rows()) + ")");
}

}  // namespace arapedit::fuzz
