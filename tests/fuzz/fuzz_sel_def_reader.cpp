// libFuzzer target: the .sel and .def readers of the deformation-benchmark format, both on
// the same bytes. The .sel vertex count is the input's token count (so well-formed inputs
// reach the accepting path) — an accepted selection must hold one status in {0,1,2} per
// vertex. An accepted .def matrix goes through rigid_motion_from_matrix, whose rotation, when
// accepted, must be finite and orthonormal with determinant +1.
#include <cmath>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "session/sel_def_import.h"

namespace {

// Whitespace-separated tokens outside '#' comments: the count a well-formed .sel would have.
int token_count(std::string_view text) {
  int count = 0;
  bool in_comment = false, in_token = false;
  for (char c : text) {
    if (c == '\n') in_comment = false;
    if (c == '#') in_comment = true;
    const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
    const bool token_char = !space && !in_comment;
    if (token_char && !in_token && count < (1 << 20)) ++count;
    in_token = token_char;
  }
  return count;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace arapedit;
  const std::string_view text = fuzz::as_text(data, size);
  const int n = token_count(text);
  fuzz::run_guarded([&] {
    const std::vector<int> status = parse_sel(text, "fuzz.sel", n);
    if (static_cast<int>(status.size()) != n) fuzz::bug("sel: status count differs from the vertex count");
    for (int s : status)
      if (s < 0 || s > 2) fuzz::bug("sel: a status outside {0,1,2} was accepted");
  });
  fuzz::run_guarded([&] {
    const Eigen::Matrix4d m = parse_def(text, "fuzz.def");
    if (!m.allFinite()) fuzz::bug("def: a non-finite matrix was accepted");
    std::vector<std::string> warnings;
    const RigidMotion motion = rigid_motion_from_matrix(m, "fuzz.def", &warnings);
    const Eigen::Matrix3d& r = motion.rotation;
    if (!r.allFinite() || !motion.translation.allFinite()) fuzz::bug("def: non-finite rigid motion");
    if ((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
        std::abs(r.determinant() - 1.0) > 1e-9)
      fuzz::bug("def: the accepted rotation is not orthonormal with determinant 1");
  });
  return 0;
}
