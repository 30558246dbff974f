#include <doctest/doctest.h>

#include <string>

#include "geometry/utf8_decode.h"

using arapedit::with_bad_bytes_escaped;

TEST_CASE("with_bad_bytes_escaped: malformed bytes and controls as \\xNN, other UTF-8 kept") {
  CHECK(with_bad_bytes_escaped("plain text") == "plain text");
  CHECK(with_bad_bytes_escaped("caf\xc3\xa9 \xe2\x82\xac") == "caf\xc3\xa9 \xe2\x82\xac");  // é and €: kept
  CHECK(with_bad_bytes_escaped("\"t\xff") == "\"t\\xff");                                   // malformed
  CHECK(with_bad_bytes_escaped("a\nb\tc\x7f") == "a\\x0ab\\x09c\\x7f");                     // C0 and DEL
  // C1 controls (U+009B is CSI: a terminal would act on what follows) go byte by byte.
  CHECK(with_bad_bytes_escaped("x\xc2\x9b[2Jy") == "x\\xc2\\x9b[2Jy");
  CHECK(with_bad_bytes_escaped(std::string("n\0l", 3)) == "n\\x00l");
  CHECK(with_bad_bytes_escaped("\xc3") == "\\xc3");  // a sequence cut short
}
