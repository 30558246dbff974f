#include <bit>
#include <cstdint>
#include <string>

#include "session/fnv1a_hash.h"
#include "session/session.h"

namespace arapedit {

MeshFingerprint fingerprint_of(const Mesh& mesh) {
  MeshFingerprint fp;
  fp.vertex_count = mesh.num_vertices();
  fp.face_count = mesh.num_faces();
  Fnv1a64 h;
  h.add(static_cast<std::uint64_t>(fp.vertex_count), 8);
  h.add(static_cast<std::uint64_t>(fp.face_count), 8);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    for (int c = 0; c < 3; ++c) h.add(std::bit_cast<std::uint64_t>(mesh.V(v, c)), 8);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) h.add(static_cast<std::uint32_t>(mesh.F(f, c)), 4);
  fp.hash = h.state;
  return fp;
}

std::string describe(const MeshFingerprint& fingerprint) {
  return std::to_string(fingerprint.vertex_count) + " vertices, " + std::to_string(fingerprint.face_count) +
         " faces, hash " + hex64(fingerprint.hash);
}

}  // namespace arapedit
