#include <doctest/doctest.h>

#include "geometry/file_names.h"
#include "geometry/mesh_io.h"

using arapedit::ascii_lower;
using arapedit::lower_case_extension;

TEST_CASE("file names: extensions are compared in lower case, ASCII letters only") {
  CHECK(lower_case_extension("arm.OBJ") == ".obj");
  CHECK(lower_case_extension("dir.v2/Arm.Session.JSON") == ".json");
  CHECK(lower_case_extension("dir.v2/README") == "");
  CHECK(ascii_lower("ÄRM.Off") == "Ärm.off");  // UTF-8 bytes kept: no locale decides them
  // Every supported extension is already in the form lower_case_extension returns.
  for (const auto& ext : arapedit::supported_mesh_extensions()) CHECK(lower_case_extension("m" + ext) == ext);
}
