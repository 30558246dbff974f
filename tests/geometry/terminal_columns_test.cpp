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
  CHECK(terminal_columns("\xE3\x81\x8B\xE3\x82\x99") == 2);              // か + voicing mark (decomposed が)
  CHECK(terminal_columns("\xE1\x84\x80\xE1\x85\xA1") == 2);              // decomposed 가: initial + vowel
  CHECK(terminal_columns("\xF0\x9F\x9A\x80") == 2);                       // rocket, U+1F680
  CHECK(terminal_columns("\xE2\xAD\x90") == 2);                           // star, U+2B50
}

TEST_CASE("terminal columns: malformed UTF-8 counts a column a byte, never reads past the end") {
  CHECK(terminal_columns("\xFF") == 1);
  CHECK(terminal_columns("\x80\x80") == 2);          // stray continuation bytes
  CHECK(terminal_columns("a\xE8\x85") == 3);         // cut short at the end: 'a' and two bytes
  CHECK(terminal_columns("\xE8" "ab") == 3);         // a lead byte without its continuation
  CHECK(terminal_columns("\xC0\xAF") == 2);          // overlong '/': two bad bytes
  CHECK(terminal_columns("\xE0\x8C\x80") == 3);      // overlong U+0300 is not a combining mark
  CHECK(terminal_columns("\xED\xA0\x80") == 3);      // a UTF-16 surrogate
  CHECK(terminal_columns("\xF4\x90\x80\x80") == 4);  // past U+10FFFF
  const std::string with_nul("a\0b", 3);
  CHECK(terminal_columns(with_nul) == 3);
}
