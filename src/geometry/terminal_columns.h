#pragma once
// How many terminal columns UTF-8 text takes, for tables a command prints: East Asian wide and
// fullwidth characters (CJK, Hangul, fullwidth forms, most emoji) take two, combining marks and
// zero-width characters none, the rest one. A fixed table, not the locale's wcwidth: the CLI
// runs in whatever locale it is given (often C), and its tables must line up the same anywhere.
// Malformed bytes count one column each (as a terminal shows a replacement character).
// Thread-safety: a pure function.
#include <cstddef>
#include <string_view>

namespace arapedit {

[[nodiscard]] std::size_t terminal_columns(std::string_view utf8);

}  // namespace arapedit
