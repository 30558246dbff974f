#pragma once
// FNV-1a (64-bit) over the little-endian bytes of each word: simple, stable across platforms and
// builds, and sensitive to every bit, which is what detecting an edited mesh or a pose file that
// does not belong to its session needs (not a cryptographic hash: nobody is assumed hostile).
// Thread-safety: a value type; hex64 is reentrant.
#include <cstdint>
#include <cstdio>
#include <string>

namespace arapedit {

struct Fnv1a64 {
  std::uint64_t state = 0xcbf29ce484222325ULL;
  /// Adds the low `bytes` bytes of `word`, least significant first.
  void add(std::uint64_t word, int bytes) {
    for (int b = 0; b < bytes; ++b) {
      state ^= (word >> (8 * b)) & 0xffULL;
      state *= 0x100000001b3ULL;
    }
  }
};

/// A hash as written in session files and messages: 16 lower-case hexadecimal digits.
inline std::string hex64(std::uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace arapedit
