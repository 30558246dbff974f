#pragma once
// One code point at a time from UTF-8 text, strictly (RFC 3629): overlong forms, UTF-16
// surrogates, values past U+10FFFF and cut-short sequences are malformed, and a malformed
// sequence is consumed one byte at a time (as a terminal shows one replacement character per
// bad byte). Thread-safety: pure functions.
#include <cstddef>
#include <string_view>

namespace arapedit {

inline constexpr char32_t kMalformedUtf8 = 0xFFFFFFFF;

/// The code point at `text[i]`, advancing `i` past it; kMalformedUtf8 (advancing one byte) when
/// the bytes there are not UTF-8. Requires i < text.size().
constexpr char32_t next_code_point(std::string_view text, std::size_t& i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  const int length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
  if (length == 0 || i + static_cast<std::size_t>(length) > text.size()) {
    ++i;
    return kMalformedUtf8;
  }
  char32_t c = length == 1 ? lead : length == 2 ? lead & 0x1F : length == 3 ? lead & 0x0F : lead & 0x07;
  for (int k = 1; k < length; ++k) {
    const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
    if ((next & 0xC0) != 0x80) {
      ++i;
      return kMalformedUtf8;
    }
    c = (c << 6) | (next & 0x3F);
  }
  constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (c < kSmallest[length] || (c >= 0xD800 && c <= 0xDFFF) || c > 0x10FFFF) {
    ++i;
    return kMalformedUtf8;
  }
  i += static_cast<std::size_t>(length);
  return c;
}

}  // namespace arapedit
