#pragma once
// Helpers shared by the test binaries: where the shared meshes live, small synthetic meshes.
#include <filesystem>
#include <optional>
#include <string>

#include "geometry/mesh.h"

namespace arapedit::test {

/// Path of ../shared/meshes/NAME, or nullopt (with a doctest MESSAGE saying the test is
/// skipped) when the shared folder is absent, so a clone elsewhere still passes.
std::optional<std::filesystem::path> shared_mesh(const std::string& name);

/// tests/data/NAME (files committed with the tests).
std::filesystem::path test_data(const std::string& name);

/// The whole content of the file at PATH, as bytes ("" when it cannot be read).
std::string read_file_bytes(const std::filesystem::path& path);

/// A fresh, empty folder under the build tree for files a test writes.
std::filesystem::path scratch_dir(const std::string& test_name);

/// A regular grid of nx×ny vertices in the z=0 plane, size sx×sy, split into triangles.
Mesh make_grid(int nx, int ny, double sx = 1.0, double sy = 1.0);

/// A closed box of resolution nx×ny×nz cells spanning [0,sx]×[0,sy]×[0,sz] (a bar when long).
Mesh make_box(int nx, int ny, int nz, double sx, double sy, double sz);

}  // namespace arapedit::test
