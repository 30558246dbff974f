#pragma once
// Blanks around text a user typed or a file gave as one item: a group name, one number of a
// comma-separated list. Spaces and tabs only (newlines end an item before it gets here).
// Thread-safety: pure function.
#include <string_view>

namespace arapedit {

/// `text` without its leading and trailing spaces and tabs; empty when it holds nothing else.
inline std::string_view trim_blanks(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

}  // namespace arapedit
