// The editor's background open (src/apps/editor/background_open.h): the thread-free job
// (read_for_editor) on meshes, sessions, subdivision, a stop request and a missing file; and
// BackgroundOpen's outcome delivery, supersede and cancel. Waits poll the outcome with a
// generous hang bound; nothing asserts a duration.
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "apps/editor/background_open.h"
#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "session/session.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::editor;

namespace {

const std::filesystem::path kAssets = std::filesystem::path(ARAPEDIT_SOURCE_DIR) / "assets";

struct RecordingCallbacks : OpenCallbacks {
  std::vector<OpenPhase> phases;
  int stop_after_phases = -1;  // >= 0: ask to stop once this many phases began
  [[nodiscard]] bool should_stop() const override {
    return stop_after_phases >= 0 && static_cast<int>(phases.size()) >= stop_after_phases;
  }
  void on_phase(OpenPhase phase, int, int, int) override { phases.push_back(phase); }
};

// Polls take() until the job delivers, for at most a minute (a hang, not a timing check).
std::optional<OpenOutcome> wait_for_outcome(BackgroundOpen& open) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < give_up) {
    if (auto outcome = open.take()) return outcome;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return std::nullopt;
}

}  // namespace

TEST_CASE("read_for_editor: a mesh, subdivided, with every phase reported in order") {
  RecordingCallbacks callbacks;
  OpenRequest request;
  request.path = kAssets / "bar.obj";
  request.subdivide = 1;
  const auto file = read_for_editor(request, callbacks);
  REQUIRE(file);
  REQUIRE(file->doc.rest);
  const int rest_vertices = 674;  // assets/bar.obj
  CHECK(file->doc.rest->num_vertices() > rest_vertices);  // subdivided once
  CHECK(file->mesh_file == std::filesystem::absolute(request.path));
  CHECK_FALSE(file->session_file);
  // A new document solves with Anderson acceleration; a session keeps its own history (below).
  CHECK(file->doc.session.anderson_history == arapedit::ui::kNewDocumentAndersonHistory);
  CHECK(callbacks.phases == std::vector<OpenPhase>{OpenPhase::reading, OpenPhase::subdividing,
                                                    OpenPhase::fingerprinting, OpenPhase::finished});
}

TEST_CASE("read_for_editor: a session brings its groups, camera and file") {
  RecordingCallbacks callbacks;
  OpenRequest request;
  request.path = kAssets / "cactus.session.json";
  const auto file = read_for_editor(request, callbacks);
  REQUIRE(file);
  CHECK(file->session_file == std::filesystem::absolute(request.path));
  CHECK(file->doc.session.groups.size() >= 2);
  CHECK(file->doc.rest->num_vertices() == 2556);
  CHECK(file->doc.session.anderson_history == 0);  // what assets/cactus.session.json saved
}

TEST_CASE("read_for_editor: the demo is a new document, with Anderson acceleration and no file") {
  RecordingCallbacks callbacks;
  OpenRequest request;
  request.path = kAssets / "cactus.session.json";
  request.demo = true;
  const auto file = read_for_editor(request, callbacks);
  REQUIRE(file);
  CHECK_FALSE(file->session_file);
  CHECK(file->doc.session.groups.size() >= 2);
  CHECK(file->doc.session.anderson_history == arapedit::ui::kNewDocumentAndersonHistory);
}

TEST_CASE("read_for_editor: a stop request between phases gives nothing; a missing file names itself") {
  RecordingCallbacks callbacks;
  callbacks.stop_after_phases = 1;  // stop once reading has begun
  OpenRequest request;
  request.path = kAssets / "bar.obj";
  request.subdivide = 2;
  CHECK_FALSE(read_for_editor(request, callbacks));
  CHECK(callbacks.phases.size() == 1);

  RecordingCallbacks plain;
  request.path = kAssets / "no_such_mesh.obj";
  request.subdivide = 0;
  CHECK_THROWS_WITH_AS(read_for_editor(request, plain), doctest::Contains("no_such_mesh.obj"), IOError);
}

TEST_CASE("read_for_editor: a recovery session reuses the open mesh even where the mesh file is gone") {
  // Work autosaved, then the mesh moved (the session opened again by locating it): the
  // recovery still names the old place, and restoring it must not need the file there.
  const auto dir = arapedit::test::scratch_dir("recovery_moved_mesh");
  std::filesystem::copy_file(kAssets / "cactus.session.json", dir / "recovery.session.json");
  std::filesystem::copy_file(kAssets / "cactus.obj", dir / "cactus.obj");
  const auto mesh = std::make_shared<const Mesh>(read_mesh(dir / "cactus.obj"));
  std::filesystem::remove(dir / "cactus.obj");

  RecordingCallbacks callbacks;
  OpenRequest request;
  request.path = dir / "recovery.session.json";
  request.recovery = true;
  request.reuse_mesh = mesh;
  request.reuse_fingerprint = fingerprint_of(*mesh);
  const auto file = read_for_editor(request, callbacks);
  REQUIRE(file);
  CHECK(file->doc.rest == mesh);  // not read again
  CHECK(file->doc.session.groups.size() >= 2);

  // Another mesh open: the recovery's own mesh must be read, and its absence is said.
  request.reuse_fingerprint.hash ^= 1;
  CHECK_THROWS_WITH_AS(read_for_editor(request, callbacks), doctest::Contains("cactus.obj' does not exist"),
                       MeshMissingError);
}

TEST_CASE("BackgroundOpen: delivers once, reports errors by message, supersedes and cancels") {
  BackgroundOpen open;
  CHECK_FALSE(open.busy());
  CHECK_FALSE(open.take());

  OpenRequest bar;
  bar.path = kAssets / "bar.obj";
  open.start(bar);
  CHECK(open.busy());
  auto outcome = wait_for_outcome(open);
  REQUIRE(outcome);
  REQUIRE(outcome->file);
  CHECK(outcome->error.empty());
  CHECK(outcome->file->doc.rest->num_vertices() == 674);
  CHECK_FALSE(open.busy());
  CHECK_FALSE(open.take());  // once

  OpenRequest missing;
  missing.path = kAssets / "no_such_mesh.obj";
  open.start(missing);
  outcome = wait_for_outcome(open);
  REQUIRE(outcome);
  CHECK_FALSE(outcome->file);
  CHECK(outcome->error.find("no_such_mesh.obj") != std::string::npos);

  // A second start supersedes the first: only the newer request's outcome arrives.
  OpenRequest big = bar;
  big.subdivide = 3;
  OpenRequest cactus;
  cactus.path = kAssets / "cactus.session.json";
  open.start(big);
  open.start(cactus);
  outcome = wait_for_outcome(open);
  REQUIRE(outcome);
  CHECK(outcome->request.path == cactus.path);
  REQUIRE(outcome->file);
  CHECK(outcome->file->doc.rest->num_vertices() == 2556);
  CHECK_FALSE(open.take());

  // Cancel: idle at once, and the dropped job's result never shows up.
  open.start(big);
  open.cancel();
  CHECK_FALSE(open.busy());
  for (int i = 0; i < 50; ++i) {
    CHECK_FALSE(open.take());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}
