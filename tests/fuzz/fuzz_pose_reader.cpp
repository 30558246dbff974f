// libFuzzer target: the pose file saved beside a session, on arbitrary bytes. The expected
// vertex count is the one the header claims (clamped) and the expected hash the FNV-1a of the
// bytes after the header, as a session naming this file would hold, so the accepting path is
// reached too. An accepted pose must have that many rows, finite values and that hash.
#include <bit>
#include <cmath>
#include <string>

#include "fuzz_support.h"
#include "session/fnv1a_hash.h"
#include "session/session_pose.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace arapedit;
  const std::string_view bytes = fuzz::as_text(data, size);
  // The count after "arapedit-pose 1 ", when it reads as a small number; else a guess.
  int vertex_count = static_cast<int>(size / 24);
  const std::size_t eol = bytes.find('\n');
  if (bytes.starts_with("arapedit-pose 1 ") && eol != std::string_view::npos && eol - 16 <= 6) {
    int n = 0;
    bool digits = eol > 16;
    for (std::size_t i = 16; i < eol; ++i) {
      digits = digits && bytes[i] >= '0' && bytes[i] <= '9';
      if (digits) n = 10 * n + (bytes[i] - '0');
    }
    if (digits) vertex_count = n;
  }
  Fnv1a64 h;
  for (std::size_t i = (eol == std::string_view::npos ? size : eol + 1); i + 8 <= size; i += 8) {
    std::uint64_t word = 0;
    for (int b = 0; b < 8; ++b) word |= static_cast<std::uint64_t>(data[i + static_cast<std::size_t>(b)]) << (8 * b);
    h.add(word, 8);
  }
  Eigen::MatrixX3d pose;
  bool accepted = false;
  fuzz::run_guarded([&] {
    pose = parse_pose(bytes, "fuzz.pose", vertex_count, h.state);
    accepted = true;
  });
  if (!accepted) return 0;
  if (pose.rows() != vertex_count) fuzz::bug("pose: accepted with another vertex count");
  if (!pose.allFinite()) fuzz::bug("pose: a non-finite value was accepted");
  if (pose_hash(pose) != h.state) fuzz::bug("pose: accepted with another hash");
  return 0;
}
