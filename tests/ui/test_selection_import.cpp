// Importing a selection into an open document: .sel with the .def beside it, .sel alone,
// .dmat, the benchmark's real cactus files, and errors that name the file.
#include <doctest/doctest.h>

#include <fstream>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "test_support.h"
#include "ui/selection_import.h"

using namespace arapedit;

namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// A bar's status per vertex: 0 (fixed) at x = 0, 2 (handle) at the far end, 1 elsewhere.
std::string bar_sel(const Mesh& bar, double length) {
  std::string sel;
  for (int v = 0; v < bar.num_vertices(); ++v) {
    const double x = bar.V(v, 0);
    sel += x < 1e-9 ? "0\n" : x > length - 1e-9 ? "2\n" : "1\n";
  }
  return sel;
}

}  // namespace

TEST_CASE("a .sel and the .def beside it replace the document's groups") {
  auto bar = std::make_shared<const Mesh>(test::make_box(4, 1, 1, 2.0, 0.5, 0.5));
  ui::EditorDocument doc = ui::make_document(bar, "bar.obj");
  doc.selection.apply(ui::SelectionOp::replace, {0, 1});
  ui::add_group_from_selection(doc, HandleRole::movable, "old", bar->V);
  const auto dir = test::scratch_dir("selection_import_sel_def");
  write_text(dir / "bar.sel", bar_sel(*bar, 2.0));
  CHECK(ui::is_selection_path(dir / "bar.sel"));
  CHECK(ui::is_selection_path("X.DMAT"));
  CHECK_FALSE(ui::is_selection_path("bar.obj"));

  SUBCASE("without a .def the handle starts at rest") {
    const ui::ImportedSelection imported = ui::read_selection_for(doc, dir / "bar.sel");
    CHECK_FALSE(imported.def_file);
    REQUIRE(imported.groups.size() == 2);
    CHECK(imported.groups[0].role == HandleRole::anchor);
    CHECK(imported.groups[1].role == HandleRole::movable);
    CHECK(imported.groups[1].translation.norm() == 0.0);
  }
  SUBCASE("with a .def its motion is the handle's") {
    write_text(dir / "bar.def", "1 0 0 0.5\n0 1 0 0\n0 0 1 -0.25\n0 0 0 1\n");
    ui::ImportedSelection imported = ui::read_selection_for(doc, dir / "bar.sel");
    REQUIRE(imported.def_file);
    CHECK(imported.def_file->filename() == "bar.def");
    REQUIRE(imported.groups.size() == 2);
    CHECK((imported.groups[1].translation - Eigen::Vector3d(0.5, 0, -0.25)).norm() < 1e-12);
    const std::size_t fixed = imported.groups[0].vertices.size();
    ui::replace_groups(doc, std::move(imported.groups));
    REQUIRE(doc.session.groups.size() == 2);
    CHECK(doc.session.groups[0].vertices.size() == fixed);
    CHECK(doc.selection.empty());
    CHECK(doc.active_group == -1);
  }
}

TEST_CASE("a .dmat gives one group per id; empty groups are left out with a warning") {
  auto bar = std::make_shared<const Mesh>(test::make_box(4, 1, 1, 2.0, 0.5, 0.5));
  ui::EditorDocument doc = ui::make_document(bar, "bar.obj");
  const auto dir = test::scratch_dir("selection_import_dmat");
  std::string dmat = "1 " + std::to_string(bar->num_vertices()) + "\n";
  for (int v = 0; v < bar->num_vertices(); ++v) dmat += v < 3 ? "0\n" : v < 5 ? "3\n" : "-1\n";
  write_text(dir / "pick.dmat", dmat);
  const ui::ImportedSelection imported = ui::read_selection_for(doc, dir / "pick.dmat");
  REQUIRE(imported.groups.size() == 2);
  CHECK(imported.groups[0].vertices == std::vector<int>{0, 1, 2});
  CHECK(imported.groups[1].vertices == std::vector<int>{3, 4});

  // A .sel without handle vertices: its empty "handle" group is not imported.
  std::string sel;
  for (int v = 0; v < bar->num_vertices(); ++v) sel += v < 2 ? "0\n" : "1\n";
  write_text(dir / "fixed_only.sel", sel);
  const ui::ImportedSelection fixed_only = ui::read_selection_for(doc, dir / "fixed_only.sel");
  REQUIRE(fixed_only.groups.size() == 1);
  CHECK(fixed_only.groups[0].name == "fixed");
  REQUIRE(fixed_only.warnings.size() == 2);
  CHECK(fixed_only.warnings.front().find("no handle vertices") != std::string::npos);
  CHECK(fixed_only.warnings.back().ends_with("groups without vertices are not imported: 'handle'"));
}

TEST_CASE("a selection for another mesh is refused, naming the file") {
  auto bar = std::make_shared<const Mesh>(test::make_box(4, 1, 1, 2.0, 0.5, 0.5));
  ui::EditorDocument doc = ui::make_document(bar, "bar.obj");
  const auto dir = test::scratch_dir("selection_import_errors");
  write_text(dir / "short.sel", "0\n1\n2\n");
  CHECK_THROWS_WITH_AS(ui::read_selection_for(doc, dir / "short.sel"), doctest::Contains("short.sel"),
                       InvalidInputError);
  CHECK_THROWS_AS(ui::read_selection_for(doc, dir / "missing.dmat"), IOError);
}

TEST_CASE("the benchmark's cactus selection imports with the group sizes its .sel implies") {
  const auto off = test::shared_mesh("cactus.off"), sel = test::shared_mesh("cactus.sel");
  if (!off || !sel) return;
  auto mesh = std::make_shared<const Mesh>(read_mesh(*off));
  ui::EditorDocument doc = ui::make_document(mesh, *off);
  const ui::ImportedSelection imported = ui::read_selection_for(doc, *sel);
  REQUIRE(imported.def_file);  // cactus.def lies beside cactus.sel
  REQUIRE(imported.groups.size() == 2);
  std::size_t fixed = 0, handle = 0;
  std::ifstream in(*sel);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;  // the file's comment lines
    fixed += line[0] == '0' ? 1 : 0;
    handle += line[0] == '2' ? 1 : 0;
  }
  CHECK(imported.groups[0].vertices.size() == fixed);
  CHECK(imported.groups[1].vertices.size() == handle);
  CHECK(imported.groups[1].translation.norm() + imported.groups[1].rotation.vec().norm() > 0.0);
}
