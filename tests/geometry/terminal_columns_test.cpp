// Terminal columns of UTF-8 text: the CLI's tables line up with wide and combining characters.
#include <doctest/doctest.h>

#include <string>

#include "geometry/terminal_columns.h"

using arapedit::terminal_columns;

TEST_CASE("terminal columns: ASCII one each, wide characters two, combining marks none") {
  CHECK(terminal_columns("") == 0);
  CHECK(terminal_columns("right arm tip") == 13);
  CHECK(terminal_columns("\xC3\xA9t\xC3\xA9") == 3);                      // été, precomposed
  CHECK(terminal_columns("e\xCC\x81t\xC3\xA9") == 3);                     // e + combining acute
  CHECK(terminal_columns("\xE8\x85\x95") == 2);                           // 腕 (arm)
  CHECK(terminal_columns("\xE5\x8F\xB3\xE8\x85\x95 tip") == 8);          // 右腕 tip
  CHECK(terminal_columns("\xED\x8C\x94") == 2);                           // 팔 (Hangul)
  CHECK(terminal_columns("\xEF\xBC\xA1") == 2);                           // fullwidth A
  CHECK(terminal_columns("\xF0\x9F\x8C\xB5") == 2);                       // cactus emoji
  CHECK(terminal_columns("a\xE2\x80\x8B" "b") == 2);                      // zero-width space
}

TEST_CASE("terminal columns: malformed UTF-8 counts a column a byte, never reads past the end") {
  CHECK(terminal_columns("\xFF") == 1);
  CHECK(terminal_columns("\x80\x80") == 2);          // stray continuation bytes
  CHECK(terminal_columns("a\xE8\x85") == 3);         // cut short at the end: 'a' and two bytes
  CHECK(terminal_columns("\xE8" "ab") == 3);         // a lead byte without its continuation
  const std::string with_nul("a\0b", 3);
  CHECK(terminal_columns(with_nul) == 3);
}
