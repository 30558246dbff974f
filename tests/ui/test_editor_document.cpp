// The editor document's group edits: a new group from the selection (taking vertices from
// other groups, its best-fit transform on a posed mesh), what it takes, deletion, renaming,
// roles, the vertex's group, resetting a transform, and applying a pose as the rest shape.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>

#include <Eigen/Geometry>

#include "geometry/errors.h"
#include "test_support.h"
#include "ui/editor_document.h"

using namespace arapedit;

namespace {

ui::EditorDocument bar_document() {
  auto mesh = std::make_shared<const Mesh>(test::make_box(6, 2, 2, 3.0, 1.0, 1.0));
  return ui::make_document(mesh, "bar.obj");
}

void select(ui::EditorDocument& doc, const std::vector<int>& vertices) {
  doc.selection.apply(ui::SelectionOp::replace, vertices);
}

}  // namespace

TEST_CASE("a new group takes its selected vertices from other groups and says which") {
  ui::EditorDocument doc = bar_document();
  const Eigen::MatrixX3d& rest = doc.rest->V;
  select(doc, {0, 1, 2, 3});
  CHECK(ui::groups_taken_by_selection(doc).empty());
  CHECK(ui::add_group_from_selection(doc, HandleRole::anchor, "", rest) == 0);
  select(doc, {4, 5});
  ui::add_group_from_selection(doc, HandleRole::movable, "tip", rest);
  REQUIRE(doc.session.groups.size() == 2);

  select(doc, {2, 3, 4, 5, 6});  // half of the anchor, all of "tip", one free vertex
  const auto taken = ui::groups_taken_by_selection(doc);
  REQUIRE(taken.size() == 2);
  CHECK(taken[0].group == 0);
  CHECK(taken[0].vertices == 2);
  CHECK_FALSE(taken[0].emptied);
  CHECK(taken[1].group == 1);
  CHECK(taken[1].vertices == 2);
  CHECK(taken[1].emptied);

  const int made = ui::add_group_from_selection(doc, HandleRole::movable, "", rest);
  REQUIRE(doc.session.groups.size() == 2);  // "tip" was emptied and removed
  CHECK(made == 1);
  CHECK(doc.active_group == 1);
  CHECK(doc.session.groups[0].vertices == std::vector<int>{0, 1});
  CHECK(doc.session.groups[1].vertices == std::vector<int>{2, 3, 4, 5, 6});
  CHECK(ui::group_of_vertex(doc, 0) == 0);
  CHECK(ui::group_of_vertex(doc, 6) == 1);
  CHECK(ui::group_of_vertex(doc, 7) == -1);
}

TEST_CASE("a group made on a posed mesh gets the rigid transform of its vertices' pose") {
  ui::EditorDocument doc = bar_document();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 0, 1)).toRotationMatrix();
  const Eigen::RowVector3d shift(0.3, -0.2, 0.5);
  Eigen::MatrixX3d posed = (doc.rest->V * r.transpose()).rowwise() + shift;
  select(doc, {10, 11, 12, 20, 30});
  ui::add_group_from_selection(doc, HandleRole::movable, "", posed);
  const HandleGroup& g = doc.session.groups[0];
  for (int v : g.vertices) {
    const Eigen::Vector3d p = doc.rest->V.row(v).transpose();
    const Eigen::Vector3d target = g.pivot + g.rotation * (p - g.pivot) + g.translation;
    CHECK((target - posed.row(v).transpose()).norm() < 1e-9);
  }
  ui::reset_group_transform(doc, 0);
  CHECK(doc.session.groups[0].translation.norm() == 0.0);
  CHECK(doc.session.groups[0].rotation.angularDistance(Eigen::Quaterniond::Identity()) == 0.0);
}

TEST_CASE("group edits validate their arguments and keep the active group pointing right") {
  ui::EditorDocument doc = bar_document();
  const Eigen::MatrixX3d& rest = doc.rest->V;
  CHECK_THROWS_AS(ui::add_group_from_selection(doc, HandleRole::movable, "", rest), InvalidInputError);
  for (int g = 0; g < 3; ++g) {
    select(doc, {g});
    ui::add_group_from_selection(doc, HandleRole::movable, "", rest);
  }
  CHECK(doc.active_group == 2);
  ui::delete_group(doc, 0);
  CHECK(doc.active_group == 1);  // the same group, one place earlier
  CHECK_THROWS_AS(ui::delete_group(doc, 5), InvalidInputError);
  CHECK_THROWS_AS(ui::rename_group(doc, 0, ""), InvalidInputError);
  ui::rename_group(doc, 0, "left");
  CHECK(doc.session.groups[0].name == "left");
  CHECK_THROWS_WITH_AS(ui::rename_group(doc, 1, "left"), "another group is already named 'left'", InvalidInputError);
  CHECK(doc.session.groups[1].name != "left");
  ui::rename_group(doc, 0, "left");  // its own name again: nothing to refuse
  CHECK_THROWS_WITH_AS(ui::rename_group(doc, 1, "   "), "a group needs a name", InvalidInputError);
  CHECK_THROWS_WITH_AS(ui::rename_group(doc, 1, "left "), "another group is already named 'left'", InvalidInputError);
  CHECK(ui::rename_group(doc, 1, "  right\t") == "right");
  CHECK(doc.session.groups[1].name == "right");
  ui::set_group_role(doc, 0, HandleRole::anchor);
  CHECK(doc.session.groups[0].role == HandleRole::anchor);
  select(doc, {0, 1, 2});
  CHECK_THROWS_AS(ui::add_group_from_selection(doc, HandleRole::movable, "", Eigen::MatrixX3d::Zero(3, 3)),
                  InvalidInputError);
  CHECK(doc.session.groups.size() == 2);  // a failed edit changes nothing
}

TEST_CASE("applying a pose as the rest shape keeps the handles where they were displayed") {
  ui::EditorDocument doc = bar_document();
  select(doc, {3, 4});
  ui::add_group_from_selection(doc, HandleRole::movable, "", doc.rest->V);
  HandleGroup& g = doc.session.groups[0];
  g.translation = Eigen::Vector3d(0.5, 0.0, -0.25);
  const Eigen::Vector3d shown_pivot = g.pivot + g.translation;
  Eigen::MatrixX3d pose = doc.rest->V;
  pose.rowwise() += Eigen::RowVector3d(0.5, 0.0, -0.25);
  const MeshFingerprint before = doc.session.fingerprint;
  ui::apply_as_rest_pose(doc, pose);
  CHECK(doc.rest->V == pose);
  CHECK(doc.session.groups[0].translation.norm() == 0.0);
  CHECK((doc.session.groups[0].pivot - shown_pivot).norm() < 1e-15);
  CHECK_FALSE(doc.session.fingerprint == before);
  Eigen::MatrixX3d bad = pose;
  bad(2, 1) = std::nan("");
  CHECK_THROWS_AS(ui::apply_as_rest_pose(doc, bad), InvalidInputError);
  CHECK_THROWS_AS(ui::apply_as_rest_pose(doc, pose.topRows(3)), InvalidInputError);
}

TEST_CASE("a group's default colour tells its role, and follows a role switch; a chosen colour stays") {
  ui::EditorDocument doc = bar_document();
  const Eigen::MatrixX3d& rest = doc.rest->V;
  // The first movable group of a new document is not the anchors' blue (it had been, while
  // anchors were red: the demo had taught blue = anchor).
  select(doc, {0, 1});
  ui::add_group_from_selection(doc, HandleRole::movable, "tip", rest);
  select(doc, {2, 3});
  ui::add_group_from_selection(doc, HandleRole::anchor, "root", rest);
  select(doc, {4, 5});
  ui::add_group_from_selection(doc, HandleRole::movable, "middle", rest);
  const auto& groups = doc.session.groups;
  CHECK(groups[0].color == group_role_color(HandleRole::movable, 0));
  CHECK(groups[1].color == group_role_color(HandleRole::anchor, 0));
  CHECK(groups[2].color == group_role_color(HandleRole::movable, 1));  // the second movable one
  CHECK(groups[0].color != groups[2].color);
  for (int k = 0; k < 8; ++k)  // the two roles' palettes share no colour
    for (int j = 0; j < 8; ++j) CHECK(group_role_color(HandleRole::anchor, k) != group_role_color(HandleRole::movable, j));

  ui::set_group_role(doc, 0, HandleRole::anchor);  // "root" wears the first anchor colour: the second
  CHECK(groups[0].color == group_role_color(HandleRole::anchor, 1));
  ui::set_group_role(doc, 0, HandleRole::movable);
  CHECK(groups[0].color == group_role_color(HandleRole::movable, 0));

  // An anchor saved by an earlier version, red: its default too, recoloured by the switch.
  doc.session.groups[1].color = Eigen::Vector3d(0.93, 0.33, 0.29);
  ui::set_group_role(doc, 1, HandleRole::movable);
  CHECK(groups[1].color == group_role_color(HandleRole::movable, 2));  // the first no other group wears
  ui::set_group_role(doc, 1, HandleRole::anchor);

  doc.session.groups[2].color = Eigen::Vector3d(0.1, 0.9, 0.9);  // chosen by the user
  ui::set_group_role(doc, 2, HandleRole::anchor);
  CHECK(groups[2].role == HandleRole::anchor);
  CHECK(groups[2].color == Eigen::Vector3d(0.1, 0.9, 0.9));
}

TEST_CASE("a new group takes a default colour no other group wears, also after a deletion") {
  // The reviewer's steps: two movable groups, the first deleted, a new one made. Counting the
  // groups of the role had given the new one the survivor's colour.
  ui::EditorDocument doc = bar_document();
  const Eigen::MatrixX3d& rest = doc.rest->V;
  select(doc, {0, 1});
  ui::add_group_from_selection(doc, HandleRole::movable, "a", rest);
  select(doc, {2, 3});
  ui::add_group_from_selection(doc, HandleRole::movable, "b", rest);
  ui::delete_group(doc, 0);
  select(doc, {4, 5});
  ui::add_group_from_selection(doc, HandleRole::movable, "c", rest);
  const auto& groups = doc.session.groups;
  REQUIRE(groups.size() == 2);
  CHECK(groups[0].color == group_role_color(HandleRole::movable, 1));  // b keeps its own
  CHECK(groups[1].color == group_role_color(HandleRole::movable, 0));  // c: the freed colour
  // A role switch picks the same way: the first anchor colour nobody wears.
  select(doc, {6, 7});
  ui::add_group_from_selection(doc, HandleRole::anchor, "d", rest);
  ui::set_group_role(doc, 0, HandleRole::anchor);
  CHECK(groups[0].color == group_role_color(HandleRole::anchor, 1));
  CHECK(groups[0].color != groups[2].color);
  // Every colour of the palette worn: the next by count, still a colour of the role.
  std::vector<HandleGroup> many(10);
  for (std::size_t i = 0; i < many.size(); ++i) many[i].color = group_role_color(HandleRole::movable, static_cast<int>(i));
  CHECK(is_role_default_color(HandleRole::movable, unused_role_color(HandleRole::movable, many)));
}

TEST_CASE("the selection goes into or out of a group, which keeps its name, role, colour and transform") {
  ui::EditorDocument doc = bar_document();
  const Eigen::MatrixX3d& rest = doc.rest->V;
  select(doc, {0, 1});
  ui::add_group_from_selection(doc, HandleRole::anchor, "root", rest);
  select(doc, {2, 3});
  ui::add_group_from_selection(doc, HandleRole::movable, "tip", rest);
  select(doc, {4});
  ui::add_group_from_selection(doc, HandleRole::movable, "lone", rest);
  doc.session.groups[1].translation = Eigen::Vector3d(0.5, 0.0, 0.0);
  const HandleGroup tip_before = doc.session.groups[1];

  // Into "tip": 3 is already in it, 1 comes from "root", 4 empties "lone" (removed), 5 was free.
  select(doc, {1, 3, 4, 5});
  const ui::GroupMembershipChange added = ui::add_selection_to_group(doc, 1);
  const auto& groups = doc.session.groups;
  REQUIRE(groups.size() == 2);
  CHECK(added.group == 1);
  CHECK(added.vertices == 3);
  CHECK(doc.active_group == 1);
  CHECK(groups[0].vertices == std::vector<int>{0});
  CHECK(groups[1].vertices == std::vector<int>{1, 2, 3, 4, 5});
  CHECK(groups[1].name == "tip");
  CHECK(groups[1].color == tip_before.color);
  CHECK(groups[1].translation == tip_before.translation);
  CHECK(groups[1].pivot == tip_before.pivot);
  select(doc, {2, 3});
  CHECK_THROWS_WITH_AS(ui::add_selection_to_group(doc, 1), "add to 'tip': every selected vertex is in it already",
                       InvalidInputError);

  // Out of "tip": the vertices become free; all of them would be a deletion, said so.
  select(doc, {2, 5});
  const ui::GroupMembershipChange removed = ui::remove_selection_from_group(doc, 1);
  CHECK(removed.vertices == 2);
  CHECK(groups[1].vertices == std::vector<int>{1, 3, 4});
  select(doc, {1, 3, 4});
  CHECK_THROWS_WITH_AS(ui::remove_selection_from_group(doc, 1),
                       "remove from 'tip': every one of its vertices is selected (delete the group instead)",
                       InvalidInputError);
  select(doc, {5});
  CHECK_THROWS_WITH_AS(ui::remove_selection_from_group(doc, 1), "remove from 'tip': none of its vertices is selected",
                       InvalidInputError);
  CHECK(groups[1].vertices == std::vector<int>{1, 3, 4});  // a refused edit changes nothing
  CHECK_THROWS_AS(ui::add_selection_to_group(doc, 7), InvalidInputError);

  // A group emptied before the target moves its index down: the change says where it is now.
  select(doc, {0, 6});
  const ui::GroupMembershipChange shifted = ui::add_selection_to_group(doc, 1);  // empties "root" (index 0)
  REQUIRE(groups.size() == 1);
  CHECK(shifted.group == 0);
  CHECK(doc.active_group == 0);
  CHECK(groups[0].name == "tip");
  CHECK(groups[0].vertices == std::vector<int>{0, 1, 3, 4, 6});
}
