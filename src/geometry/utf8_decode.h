#pragma once
// One code point at a time from UTF-8 text, strictly (RFC 3629): overlong forms, UTF-16
// surrogates, values past U+10FFFF and cut-short sequences are malformed, and a malformed
// sequence is consumed one byte at a time (as a terminal shows one replacement character per
// bad byte). Thread-safety: pure functions.
#include <cstddef>
#include <string>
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

/// `text` with each malformed byte and each control character (C0 below 0x20, 0x7F, and C1
/// U+0080–U+009F, which terminals act on) written as \xNN per byte, other UTF-8 kept: safe to
/// print in a message quoting a file's bytes.
inline std::string with_bad_bytes_escaped(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t start = i;
    const char32_t c = next_code_point(text, i);
    if (c == kMalformedUtf8 || c < 0x20 || (c >= 0x7F && c <= 0x9F)) {
      for (std::size_t b = start; b < i; ++b) {
        const auto byte = static_cast<unsigned char>(text[b]);
        out += "\\x";
        out += kHex[byte >> 4];
        out += kHex[byte & 15];
      }
    } else {
      out.append(text.substr(start, i - start));
    }
  }
  return out;
}

}  // namespace arapedit
