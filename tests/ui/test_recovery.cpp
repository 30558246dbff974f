// The recovery autosaver: what it writes and when, the pose kept beside the session, and the
// lock that keeps two editors on one document out of each other's recovery files.
#include <doctest/doctest.h>

#include <optional>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>

#include "geometry/atomic_file.h"
#include "geometry/procedural_shapes.h"
#include "session/session.h"
#include "ui/recovery.h"
#include "test_support.h"

using namespace arapedit;

namespace {

struct Document {
  std::shared_ptr<const Mesh> mesh = std::make_shared<const Mesh>(make_cactus(1));
  Session session;
  Document() {
    session.mesh_path = "cactus.mesh.obj";
    session.fingerprint = fingerprint_of(*mesh);
  }
};

constexpr std::chrono::seconds kWait(60);

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::shared_ptr<const Eigen::MatrixX3d> posed(const Mesh& mesh, double shift) {
  auto pose = std::make_shared<Eigen::MatrixX3d>(mesh.V);
  pose->col(0).array() += shift;
  return pose;
}

// One autosave of `session` on `mesh` with `pose`, waited for; an error fails the test.
void autosave_once(ui::Autosaver& saver, const Session& session, const std::shared_ptr<const Mesh>& mesh,
                   const std::shared_ptr<const Eigen::MatrixX3d>& pose, std::uint64_t change_count) {
  const auto now = ui::Autosaver::Clock::now();
  saver.note_change(change_count, now);
  saver.write(session, mesh, true, pose, change_count, now);
  REQUIRE(saver.wait_written(kWait));
  REQUIRE_FALSE(saver.take_error());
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
  const auto moving = posed(*doc.mesh, 0.1), settled = posed(*doc.mesh, 0.2);
  CHECK_FALSE(saver.pose_due(moving, now));  // nothing written yet: the change count decides
  saver.note_change(1, now);
  REQUIRE(saver.due(1, now));
  saver.write(doc.session, doc.mesh, true, moving, 1, now);
  REQUIRE(saver.wait_written(kWait));  // written on the autosaver's helper thread
  CHECK_FALSE(saver.take_error());
  CHECK(std::filesystem::exists(files.pose));
  CHECK(std::filesystem::exists(files.mesh));
  CHECK_FALSE(saver.due(1, now));
  CHECK_FALSE(saver.pose_due(moving, now));  // the same snapshot: nothing new
  CHECK(saver.pose_due(settled, now));       // the solve went on after the write
  saver.write(doc.session, doc.mesh, true, settled, 1, now);
  REQUIRE(saver.wait_written(kWait));
  const LoadedSession loaded = open_session_with_mesh(files.session);
  REQUIRE(loaded.pose);
  CHECK(loaded.pose->isApprox(*settled));
  CHECK_FALSE(loaded.session.pose->converged);
  // The same pose, now known converged (a pose put back, confirmed after the write): its claim is due.
  CHECK_FALSE(saver.pose_due(settled, now, false));
  CHECK(saver.pose_due(settled, now, true));
  saver.write(doc.session, doc.mesh, true, settled, 1, now, true, 0.25);
  REQUIRE(saver.wait_written(kWait));
  CHECK_FALSE(saver.pose_due(settled, now, true));
  const LoadedSession claimed = open_session_with_mesh(files.session);
  REQUIRE(claimed.session.pose);
  CHECK(claimed.session.pose->converged);
  CHECK(claimed.session.pose->energy == 0.25);
  // Back at rest: no pose is named (a restore solves from rest, which is where it was).
  const auto rest = std::make_shared<const Eigen::MatrixX3d>(doc.mesh->V);
  CHECK(saver.pose_due(rest, now));
  saver.write(doc.session, doc.mesh, true, rest, 1, now);
  REQUIRE(saver.wait_written(kWait));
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
    first.write(doc.session, doc.mesh, true, posed(*doc.mesh, 0.1), 1, now);
    REQUIRE(first.wait_written(kWait));
    {
      ui::Autosaver second(files, std::chrono::milliseconds(0));
      CHECK(second.locked_by_another_editor());
      second.note_change(7, now);
      CHECK_FALSE(second.due(7, now));
      CHECK_FALSE(second.pose_due(posed(*doc.mesh, 0.3), now));
      second.clear(7);
      CHECK(std::filesystem::exists(files.session));
      CHECK(std::filesystem::exists(files.pose));
    }
  }
  // The first is gone (closed, or killed: the kernel drops its lock): the next one owns it.
  {
    ui::Autosaver next(files, std::chrono::milliseconds(0));
    CHECK_FALSE(next.locked_by_another_editor());
    CHECK(std::filesystem::exists(files.lock));  // the first one kept its lock file: work to recover
    next.clear(0);
    CHECK_FALSE(std::filesystem::exists(files.session));
  }
  // Released with nothing to recover, the lock file goes too: one per document would pile up.
  CHECK_FALSE(std::filesystem::exists(files.lock));
}

TEST_CASE("after a released lock file is removed, the next editor makes and holds a new one") {
  const auto dir = test::scratch_dir("recovery_lock_unlinked");
  const ui::RecoveryFiles files = ui::recovery_files_for(dir, "demo", "cactus-demo");
  std::optional<ui::Autosaver> first(std::in_place, files, std::chrono::milliseconds(0));
  REQUIRE_FALSE(first->locked_by_another_editor());
  first.reset();
  ui::Autosaver second(files, std::chrono::milliseconds(0));
  CHECK_FALSE(second.locked_by_another_editor());
  CHECK(std::filesystem::exists(files.lock));
  ui::Autosaver third(files, std::chrono::milliseconds(0));
  CHECK(third.locked_by_another_editor());
}

TEST_CASE("an autosave that fails says why, from its helper thread") {
  const auto dir = test::scratch_dir("recovery_failure");
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "not-a-folder") << "a file where the recovery folder should be"; }
  const ui::RecoveryFiles files = ui::recovery_files_for(dir / "not-a-folder", "demo", "cactus-demo");
  Document doc;
  ui::Autosaver saver(files, std::chrono::milliseconds(0));
  const auto now = ui::Autosaver::Clock::now();
  saver.note_change(1, now);
  saver.write(doc.session, doc.mesh, true, nullptr, 1, now);
  REQUIRE(saver.wait_written(kWait));
  const std::optional<std::string> error = saver.take_error();
  REQUIRE(error);
  CHECK(error->find("not-a-folder") != std::string::npos);
  CHECK_FALSE(saver.take_error());  // once
  // Failing, not "autosaved", until a write succeeds (the status bar reads these).
  REQUIRE(saver.failing());
  CHECK(*saver.failing() == *error);
  CHECK(saver.completed_writes() == 0);
  CHECK(saver.queued_writes() == 1);
  // The change's write, finished: what take_error says of it.
  const auto write_change = [&](std::uint64_t change) {
    saver.note_change(change, now);
    saver.write(doc.session, doc.mesh, true, nullptr, change, now);
    REQUIRE(saver.wait_written(kWait));
    return saver.take_error();
  };
  CHECK(write_change(2));
  CHECK(saver.failing());
  CHECK(saver.completed_writes() == 0);

  std::filesystem::remove(dir / "not-a-folder");  // the folder can be made now
  CHECK_FALSE(write_change(3));
  CHECK_FALSE(saver.failing());
  CHECK(saver.completed_writes() == 1);
  CHECK(std::filesystem::exists(files.session));
}

TEST_CASE("an autosave of a session that cannot be saved leaves the last recovery files as they were") {
  const auto dir = test::scratch_dir("recovery_refused_session");
  const ui::RecoveryFiles files = ui::recovery_files_for(dir, "demo", "cactus-demo");
  Document doc;
  ui::Autosaver saver(files, std::chrono::milliseconds(0));
  const auto now = ui::Autosaver::Clock::now();
  saver.note_change(1, now);
  saver.write(doc.session, doc.mesh, true, posed(*doc.mesh, 0.1), 1, now);
  REQUIRE(saver.wait_written(kWait));
  REQUIRE_FALSE(saver.take_error());
  REQUIRE(std::filesystem::exists(files.session));
  REQUIRE(std::filesystem::exists(files.pose));
  const auto session_bytes = file_bytes(files.session), pose_bytes = file_bytes(files.pose);
  // A tolerance typed as 1e400 reads as infinity: the session is refused, and nothing of the
  // last good recovery (session, pose) is replaced or removed.
  Session refused = doc.session;
  refused.tolerance = std::numeric_limits<double>::infinity();
  saver.note_change(2, now);
  saver.write(refused, doc.mesh, true, posed(*doc.mesh, 0.2), 2, now);
  REQUIRE(saver.wait_written(kWait));
  const std::optional<std::string> error = saver.take_error();
  REQUIRE(error);
  CHECK(error->find("not saved: solver.tolerance") != std::string::npos);
  CHECK(file_bytes(files.session) == session_bytes);
  CHECK(file_bytes(files.pose) == pose_bytes);
  CHECK_FALSE(saver.due(2, now));  // counted as done: the next change tries again, not every frame
}

TEST_CASE("an autosave writes a new mesh copy or pose beside the files the recovery session names, never over them") {
  // A write that fails after the new pose or mesh copy but before the session (a full disk)
  // must leave the last session with the very files it names, so each new file goes to the
  // slot that session does not name.
  const auto dir = test::scratch_dir("recovery_slots");
  const ui::RecoveryFiles files = ui::recovery_files_for(dir, "demo", "cactus-demo");
  Document doc;
  const auto now = ui::Autosaver::Clock::now();
  auto named = [&] {
    const LoadedSession loaded = open_session_with_mesh(files.session);
    REQUIRE(loaded.session.pose);
    return std::pair{std::filesystem::absolute(loaded.session.mesh_path), std::filesystem::absolute(loaded.session.pose->path)};
  };
  std::pair<std::filesystem::path, std::filesystem::path> third;
  {
    ui::Autosaver saver(files, std::chrono::milliseconds(0));
    saver.note_change(1, now);
    saver.write(doc.session, doc.mesh, true, posed(*doc.mesh, 0.1), 1, now);
    REQUIRE(saver.wait_written(kWait));
    REQUIRE_FALSE(saver.take_error());
    const auto first = named();
    CHECK(files.is_mesh_copy(first.first));

    const auto second_pose = posed(*doc.mesh, 0.2);
    saver.write(doc.session, doc.mesh, true, second_pose, 1, now);
    REQUIRE(saver.wait_written(kWait));
    REQUIRE_FALSE(saver.take_error());
    const auto second = named();
    CHECK(second.first == first.first);    // the same mesh object: its copy is not written again
    CHECK(second.second != first.second);  // the new pose beside the named one, not over it
    CHECK_FALSE(std::filesystem::exists(first.second));  // then the stale slot goes
    CHECK(open_session_with_mesh(files.session).pose->isApprox(*second_pose));

    // A new rest mesh (apply as rest pose): its copy beside the named one too.
    auto moved = std::make_shared<Mesh>(*doc.mesh);
    moved->V.col(1).array() += 0.5;
    Session moved_session = doc.session;
    moved_session.fingerprint = fingerprint_of(*moved);
    const std::shared_ptr<const Mesh> moved_mesh = moved;
    saver.write(moved_session, moved_mesh, true, posed(*moved_mesh, 0.1), 2, now);
    REQUIRE(saver.wait_written(kWait));
    REQUIRE_FALSE(saver.take_error());
    third = named();
    CHECK(third.first != second.first);
    CHECK_FALSE(std::filesystem::exists(second.first));
    CHECK(files.is_mesh_copy(third.first));
  }
  // A later run (the work restored) learns which slots the session on disk names before its
  // first write.
  {
    Document later;
    auto moved = std::make_shared<Mesh>(*later.mesh);
    moved->V.col(1).array() += 0.5;
    Session moved_session = later.session;
    moved_session.fingerprint = fingerprint_of(*moved);
    const std::shared_ptr<const Mesh> moved_mesh = moved;
    ui::Autosaver saver(files, std::chrono::milliseconds(0));
    saver.note_change(1, now);
    saver.write(moved_session, moved_mesh, true, posed(*moved_mesh, 0.3), 1, now);
    REQUIRE(saver.wait_written(kWait));
    REQUIRE_FALSE(saver.take_error());
    const auto fourth = named();
    CHECK(fourth.first != third.first);
    CHECK(fourth.second != third.second);
    saver.clear(1);
  }
  for (int slot = 0; slot < 2; ++slot) {
    CHECK_FALSE(std::filesystem::exists(files.mesh_slot(slot)));
    CHECK_FALSE(std::filesystem::exists(files.pose_slot(slot)));
  }
  CHECK_FALSE(std::filesystem::exists(files.session));
}

namespace {

// Atomic writes fail past `bytes` (a full disk) while this lives.
class WriteFailureAfter {
 public:
  explicit WriteFailureAfter(std::size_t bytes) { set_atomic_write_failure_after_bytes_for_testing(bytes); }
  ~WriteFailureAfter() { set_atomic_write_failure_after_bytes_for_testing(0); }
  WriteFailureAfter(const WriteFailureAfter&) = delete;
  WriteFailureAfter& operator=(const WriteFailureAfter&) = delete;
};

}  // namespace

TEST_CASE("an autosave whose session write fails after its pose leaves the last session with the files it names") {
  // The failure injected where it hurts: the new pose written, the session's write then failing
  // (a full disk, from a byte count between the two files' sizes).
  const auto dir = test::scratch_dir("recovery_failed_session_write");
  const ui::RecoveryFiles files = ui::recovery_files_for(dir, "bar", "bar");
  const std::shared_ptr<const Mesh> mesh = std::make_shared<const Mesh>(make_plane_grid(2, 2, 1.0, 1.0));
  Session session;
  session.mesh_path = "bar.obj";
  session.fingerprint = fingerprint_of(*mesh);
  for (int g = 0; g < 4; ++g) {  // a session larger than the pose, whatever the format's overhead
    HandleGroup group;
    group.name = "group " + std::to_string(g) + std::string(200, 'x');
    group.vertices = {g};
    session.groups.push_back(group);
  }
  ui::Autosaver saver(files, std::chrono::milliseconds(0));
  const auto first_pose = posed(*mesh, 0.1);
  autosave_once(saver, session, mesh, first_pose, 1);
  const std::string session_before = file_bytes(files.session);
  const LoadedSession first = open_session_with_mesh(files.session);
  REQUIRE(first.session.pose);
  const std::filesystem::path first_pose_file = first.session.pose->path;
  const auto pose_size = std::filesystem::file_size(first_pose_file);
  const auto mesh_size = std::filesystem::file_size(first.session.mesh_path);
  REQUIRE(session_before.size() > std::max(pose_size, mesh_size) + 256);
  {
    const WriteFailureAfter full_disk(std::max(pose_size, mesh_size) + 128);
    const auto now = ui::Autosaver::Clock::now();
    saver.note_change(2, now);
    saver.write(session, mesh, true, posed(*mesh, 0.2), 2, now);
    REQUIRE(saver.wait_written(kWait));
    const std::optional<std::string> error = saver.take_error();
    REQUIRE(error);
    CHECK(error->find(files.session.filename().string()) != std::string::npos);
  }
  // The failure hit the session's write, after the new pose went into the spare slot.
  const bool first_in_slot_0 = std::filesystem::equivalent(first_pose_file, files.pose_slot(0));
  CHECK(std::filesystem::exists(files.pose_slot(first_in_slot_0 ? 1 : 0)));
  // The session on disk is the last one, and what it names is there and is its own.
  CHECK(file_bytes(files.session) == session_before);
  const LoadedSession after = open_session_with_mesh(files.session);
  REQUIRE(after.pose);
  CHECK(*after.pose == *first_pose);
  CHECK(after.session.pose->path == first_pose_file);
  // The limit lifted, the next autosave goes through and the spare slot is the stale one.
  autosave_once(saver, session, mesh, posed(*mesh, 0.3), 3);
  const LoadedSession third = open_session_with_mesh(files.session);
  REQUIRE(third.pose);
  CHECK(third.session.pose->path != first_pose_file);
  CHECK_FALSE(std::filesystem::exists(first_pose_file));
  saver.clear(3);
}

TEST_CASE("a later run's first autosave goes beside both files the earlier run's session names") {
  // The earlier run wrote once: its session names slot 0 of both the mesh copy and the pose. A
  // later run that did not learn that would write its first mesh copy and pose over them.
  const auto dir = test::scratch_dir("recovery_later_run");
  const ui::RecoveryFiles files = ui::recovery_files_for(dir, "demo", "cactus-demo");
  {
    Document earlier;
    ui::Autosaver saver(files, std::chrono::milliseconds(0));
    autosave_once(saver, earlier.session, earlier.mesh, posed(*earlier.mesh, 0.1), 1);
  }
  // The recovery session on disk names these slots of the mesh copy and the pose.
  auto check_named_slots = [&](int mesh_slot, int pose_slot) {
    const LoadedSession loaded = open_session_with_mesh(files.session);
    REQUIRE(loaded.session.pose);
    CHECK(std::filesystem::equivalent(loaded.session.mesh_path, files.mesh_slot(mesh_slot)));
    CHECK(std::filesystem::equivalent(loaded.session.pose->path, files.pose_slot(pose_slot)));
  };
  check_named_slots(0, 0);
  {
    Document later;  // another process: another mesh object of the same shape
    ui::Autosaver saver(files, std::chrono::milliseconds(0));
    autosave_once(saver, later.session, later.mesh, posed(*later.mesh, 0.2), 1);
    check_named_slots(1, 1);
    CHECK_FALSE(std::filesystem::exists(files.mesh_slot(0)));  // stale once the new session is down
    CHECK_FALSE(std::filesystem::exists(files.pose_slot(0)));
    saver.clear(1);
  }
}
