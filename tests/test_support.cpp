#include "test_support.h"

#include <doctest/doctest.h>

#include <fstream>
#include <sstream>

#include "geometry/procedural_shapes.h"

namespace arapedit::test {

std::optional<std::filesystem::path> shared_mesh(const std::string& name) {
  std::filesystem::path path = std::filesystem::path(ARAPEDIT_SHARED_MESHES) / name;
  if (!std::filesystem::exists(path)) {
    MESSAGE("skipped: shared mesh " << path.string() << " is absent (../shared/meshes not beside the checkout)");
    return std::nullopt;
  }
  return path;
}

std::filesystem::path test_data(const std::string& name) {
  return std::filesystem::path(ARAPEDIT_TEST_DATA) / name;
}

std::string read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::filesystem::path scratch_dir(const std::string& test_name) {
  std::filesystem::path dir = std::filesystem::path(ARAPEDIT_TEST_OUTPUT) / test_name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

Mesh make_grid(int nx, int ny, double sx, double sy) { return make_plane_grid(nx, ny, sx, sy); }

Mesh make_box(int nx, int ny, int nz, double sx, double sy, double sz) {
  return make_bar(BarShape{nx, ny, nz, sx, sy, sz});
}

}  // namespace arapedit::test
