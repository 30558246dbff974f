// The recovery autosaver: what it writes and when, the pose kept beside the session, and the
// lock that keeps two editors on one document out of each other's recovery files.
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "geometry/procedural_shapes.h"
#include "session/session.h"
#include "ui/recovery.h"
#include "test_support.h"

using namespace arapedit;

namespace {

struct Document {
  Mesh mesh = make_cactus(1);
  Session session;
  Document() {
    session.mesh_path = "cactus.mesh.obj";
    session.fingerprint = fingerprint_of(mesh);
  }
};

std::shared_ptr<const Eigen::MatrixX3d> posed(const Mesh& mesh, double shift) {
  auto pose = std::make_shared<Eigen::MatrixX3d>(mesh.V);
  pose->col(0).array() += shift;
  return pose;
}

}  // namespace

TEST_CASE("the autosave keeps the pose beside the session, and once more when the pose settled") {
  const auto dir = test::scratch_dir("recovery_pose");
  const ui::RecoveryFiles files = ui::recovery_files_for(dir, "session:/x/arm.session.json", "arm");
  CHECK(files.pose.filename() == files.session.filename().string().substr(0, files.session.filename().string().size() - 13) + ".pose");
  Document doc;
  ui::Autosaver saver(files, std::chrono::milliseconds(0));
  REQUIRE_FALSE(saver.locked_by_another_editor());
  const auto now = ui::Autosaver::Clock::now();
  const auto moving = posed(doc.mesh, 0.1), settled = posed(doc.mesh, 0.2);
  CHECK_FALSE(saver.pose_due(moving, now));  // nothing written yet: the change count decides
  saver.note_change(1, now);
  REQUIRE(saver.due(1, now));
  saver.write(doc.session, &doc.mesh, &doc.mesh, moving, doc.mesh.V, 1, now);
  CHECK(std::filesystem::exists(files.pose));
  CHECK_FALSE(saver.due(1, now));
  CHECK_FALSE(saver.pose_due(moving, now));  // the same snapshot: nothing new
  CHECK(saver.pose_due(settled, now));       // the solve went on after the write
  saver.write(doc.session, &doc.mesh, &doc.mesh, settled, doc.mesh.V, 1, now);
  const LoadedSession loaded = open_session_with_mesh(files.session);
  REQUIRE(loaded.pose);
  CHECK(loaded.pose->isApprox(*settled));
  // Back at rest: no pose is named (a restore solves from rest, which is where it was).
  const auto rest = std::make_shared<const Eigen::MatrixX3d>(doc.mesh.V);
  CHECK(saver.pose_due(rest, now));
  saver.write(doc.session, &doc.mesh, &doc.mesh, rest, doc.mesh.V, 1, now);
  CHECK_FALSE(open_session_with_mesh(files.session).pose);
  // Discarded: no more writes of the pose, whatever it does.
  saver.clear(1);
  CHECK_FALSE(std::filesystem::exists(files.session));
  CHECK_FALSE(std::filesystem::exists(files.pose));
  CHECK_FALSE(saver.pose_due(settled, now));
}

TEST_CASE("a second editor on the document neither writes nor removes the first one's recovery files") {
  const auto dir = test::scratch_dir("recovery_lock");
  const ui::RecoveryFiles files = ui::recovery_files_for(dir, "demo", "cactus-demo");
  Document doc;
  const auto now = ui::Autosaver::Clock::now();
  {
    ui::Autosaver first(files, std::chrono::milliseconds(0));
    REQUIRE_FALSE(first.locked_by_another_editor());
    first.note_change(1, now);
    first.write(doc.session, &doc.mesh, &doc.mesh, posed(doc.mesh, 0.1), doc.mesh.V, 1, now);
    {
      ui::Autosaver second(files, std::chrono::milliseconds(0));
      CHECK(second.locked_by_another_editor());
      second.note_change(7, now);
      CHECK_FALSE(second.due(7, now));
      CHECK_FALSE(second.pose_due(posed(doc.mesh, 0.3), now));
      second.clear(7);
      CHECK(std::filesystem::exists(files.session));
      CHECK(std::filesystem::exists(files.pose));
    }
  }
  // The first is gone (closed, or killed: the kernel drops its lock): the next one owns it.
  ui::Autosaver next(files, std::chrono::milliseconds(0));
  CHECK_FALSE(next.locked_by_another_editor());
  next.clear(0);
  CHECK_FALSE(std::filesystem::exists(files.session));
}
