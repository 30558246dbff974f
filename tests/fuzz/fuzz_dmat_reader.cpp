// libFuzzer target: the .dmat reader (ASCII and binary) and the selection import on arbitrary
// bytes. An accepted matrix must hold rows x cols finite values; when its shape is a
// per-vertex selection, the imported session must pass validate_session.
#include <cmath>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "session/dmat_import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace arapedit;
  DmatMatrix m;
  bool accepted = false;
  fuzz::run_guarded([&] {
    m = parse_dmat(fuzz::as_text(data, size), "fuzz.dmat");
    accepted = true;
  });
  if (!accepted) return 0;
  if (m.rows < 0 || m.cols < 0 || m.values.size() != static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols))
    fuzz::bug("dmat: value count differs from rows x cols");
  for (double v : m.values)
    if (!std::isfinite(v)) fuzz::bug("dmat: a non-finite value was accepted");
  // A mesh with one vertex per value (positions along x) makes every shape a candidate.
  const auto n = static_cast<Eigen::Index>(m.values.size());
  if (n == 0 || n > (1 << 16)) return 0;
  Mesh mesh;
  mesh.V = Eigen::MatrixX3d::Zero(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) mesh.V(i, 0) = static_cast<double>(i);
  Session s;
  accepted = false;
  fuzz::run_guarded([&] {
    std::vector<std::string> warnings;
    s = session_from_dmat(mesh, "fuzz.off", m, "fuzz.dmat", &warnings);
    accepted = true;
  });
  if (!accepted) return 0;
  try {
    validate_session(s);
  } catch (const std::exception& e) {
    fuzz::bug(std::string("dmat import gave an invalid session: ") + e.what());
  }
  return 0;
}
