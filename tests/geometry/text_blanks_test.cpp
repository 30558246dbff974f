#include <doctest/doctest.h>

#include "geometry/text_blanks.h"

using arapedit::trim_blanks;

TEST_CASE("trim_blanks: spaces and tabs around an item go, those inside stay") {
  CHECK(trim_blanks("  left arm\t") == "left arm");
  CHECK(trim_blanks("30") == "30");
  CHECK(trim_blanks(" \t ").empty());
  CHECK(trim_blanks("").empty());
  CHECK(trim_blanks("\tx") == "x");
  CHECK(trim_blanks("a \n") == "a \n");  // only spaces and tabs: a newline is not the item's blank
}
