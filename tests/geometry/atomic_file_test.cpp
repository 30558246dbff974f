// write_file_atomically: content lands whole or not at all; failures keep the old file and
// leave no temporary files behind.
#include <doctest/doctest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "test_support.h"

namespace {

std::vector<std::string> listing(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Resets the failure hook even when a check throws.
struct FailureHook {
  explicit FailureHook(std::size_t bytes) { arapedit::set_atomic_write_failure_after_bytes_for_testing(bytes); }
  ~FailureHook() { arapedit::set_atomic_write_failure_after_bytes_for_testing(0); }
};

}  // namespace

TEST_CASE("atomic write creates and replaces a file, leaving only the target") {
  auto dir = arapedit::test::scratch_dir("atomic_basic");
  auto p = dir / "out.txt";
  arapedit::write_file_atomically(p, "first");
  CHECK(arapedit::test::read_file_bytes(p) == "first");
  arapedit::write_file_atomically(p, std::string(100000, 'x'));
  CHECK(arapedit::test::read_file_bytes(p) == std::string(100000, 'x'));
  arapedit::write_file_atomically(p, "");
  CHECK(arapedit::test::read_file_bytes(p).empty());
  CHECK(listing(dir) == std::vector<std::string>{"out.txt"});
}

TEST_CASE("a simulated full disk keeps the old file intact and removes the temporary") {
  auto dir = arapedit::test::scratch_dir("atomic_enospc");
  auto p = dir / "session.txt";
  arapedit::write_file_atomically(p, "OLD CONTENT");
  {
    FailureHook hook(10);
    std::string msg;
    try {
      arapedit::write_file_atomically(p, std::string(5000, 'n'));
    } catch (const arapedit::IOError& e) {
      msg = e.what();
    }
    CAPTURE(msg);
    CHECK(msg.find(p.string()) == 0);
    CHECK(msg.find("No space left on device") != std::string::npos);
  }
  CHECK(arapedit::test::read_file_bytes(p) == "OLD CONTENT");
  CHECK(listing(dir) == std::vector<std::string>{"session.txt"});

  // Same through write_mesh, failing in the middle of a large mesh.
  auto mesh_path = dir / "grid.obj";
  arapedit::Mesh small = arapedit::test::make_grid(3, 3);
  arapedit::write_mesh(mesh_path, small);
  const std::string before = arapedit::test::read_file_bytes(mesh_path);
  {
    FailureHook hook(200000);
    CHECK_THROWS_AS(arapedit::write_mesh(mesh_path, arapedit::test::make_grid(200, 200)), arapedit::IOError);
  }
  CHECK(arapedit::test::read_file_bytes(mesh_path) == before);
  CHECK(listing(dir) == std::vector<std::string>{"grid.obj", "session.txt"});
  // With the hook off again the big write succeeds.
  arapedit::write_mesh(mesh_path, arapedit::test::make_grid(200, 200));
  CHECK(arapedit::read_mesh(mesh_path).num_vertices() == 200 * 200);
}

TEST_CASE("an exception from the producer propagates and the old file survives") {
  auto dir = arapedit::test::scratch_dir("atomic_throw");
  auto p = dir / "a.txt";
  arapedit::write_file_atomically(p, "keep me");
  CHECK_THROWS_WITH_AS(arapedit::write_file_atomically(p,
                                                       [](std::FILE* f) {
                                                         std::fputs("partial", f);
                                                         throw std::runtime_error("producer failed");
                                                       }),
                       "producer failed", std::runtime_error);
  CHECK(arapedit::test::read_file_bytes(p) == "keep me");
  CHECK(listing(dir) == std::vector<std::string>{"a.txt"});
}

TEST_CASE("a rename that fails for a new file says the file could not be created, and leaves no temporary") {
  // A folder put at the name while the content was written (another program, say): the
  // rename cannot take its place, and the folder with its contents stays as it was.
  auto dir = arapedit::test::scratch_dir("atomic_rename_new");
  const auto p = dir / "new.txt";
  CHECK_THROWS_WITH_AS(arapedit::write_file_atomically(p,
                                                       [&](std::FILE* f) {
                                                         std::fputs("content", f);
                                                         std::filesystem::create_directories(p);
                                                         arapedit::write_file_atomically(p / "inside.txt", "kept");
                                                       }),
                       (p.string() + ": cannot create the file: Is a directory").c_str(), arapedit::IOError);
  CHECK(listing(dir) == std::vector<std::string>{"new.txt"});
  CHECK(listing(p) == std::vector<std::string>{"inside.txt"});
  CHECK(arapedit::test::read_file_bytes(p / "inside.txt") == "kept");
}

TEST_CASE("permissions of the replaced file are kept; symlinks are followed") {
  auto dir = arapedit::test::scratch_dir("atomic_mode");
  auto p = dir / "m.txt";
  arapedit::write_file_atomically(p, "1");
  REQUIRE(::chmod(p.c_str(), 0640) == 0);
  arapedit::write_file_atomically(p, "2");
  struct stat st {};
  REQUIRE(::stat(p.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0640);

  std::filesystem::create_symlink(p, dir / "link.txt");
  arapedit::write_file_atomically(dir / "link.txt", "3");
  CHECK(std::filesystem::is_symlink(dir / "link.txt"));
  CHECK(arapedit::test::read_file_bytes(p) == "3");
}

TEST_CASE("a FIFO named as the output is kept, not replaced by a file") {
  auto dir = arapedit::test::scratch_dir("atomic_fifo");
  auto p = dir / "out.obj";
  std::filesystem::remove(p);
  REQUIRE(::mkfifo(p.c_str(), 0600) == 0);
  const std::string message = p.string() + ": a FIFO, not a regular file: not replaced; name a file";
  CHECK_THROWS_WITH_AS(arapedit::check_atomic_write_target(p), message.c_str(), arapedit::IOError);
  CHECK_THROWS_WITH_AS(arapedit::write_file_atomically(p, "new"), message.c_str(), arapedit::IOError);
  CHECK(std::filesystem::is_fifo(p));
}

TEST_CASE("a write-protected file is kept, named with its mode; the check before the work says so too") {
  auto dir = arapedit::test::scratch_dir("atomic_protected");
  auto p = dir / "out.obj";
  arapedit::write_file_atomically(p, "kept");
  REQUIRE(::chmod(p.c_str(), 0444) == 0);
  const std::string message = p.string() + ": is write-protected (mode 0444): not replaced; make it writable or name another file";
  CHECK_THROWS_WITH_AS(arapedit::write_file_atomically(p, "new"), message.c_str(), arapedit::IOError);
  CHECK_THROWS_WITH_AS(arapedit::check_atomic_write_target(p), message.c_str(), arapedit::IOError);
  CHECK(arapedit::test::read_file_bytes(p) == "kept");
  // Through a link: the file it names is the one kept.
  std::filesystem::create_symlink(p, dir / "link.obj");
  CHECK_THROWS_AS(arapedit::write_file_atomically(dir / "link.obj", "new"), arapedit::IOError);
  CHECK(arapedit::test::read_file_bytes(p) == "kept");
  // No temporary is left behind.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  CHECK(entries == 2);
  REQUIRE(::chmod(p.c_str(), 0644) == 0);
  arapedit::write_file_atomically(p, "new");
  CHECK(arapedit::test::read_file_bytes(p) == "new");
}

TEST_CASE("a dangling symlink is written through, as one to an existing file") {
  auto dir = arapedit::test::scratch_dir("atomic_dangling");
  std::filesystem::create_symlink("made.txt", dir / "link.txt");  // relative, to nothing yet
  arapedit::write_file_atomically(dir / "link.txt", "through");
  CHECK(std::filesystem::is_symlink(dir / "link.txt"));
  CHECK(arapedit::test::read_file_bytes(dir / "made.txt") == "through");
}

TEST_CASE("another user's symbolic link in a sticky shared folder is not followed (the kernel's protected_symlinks)") {
  auto dir = arapedit::test::scratch_dir("atomic_shared_link");
  REQUIRE(::chmod(dir.c_str(), 01777) == 0);
  std::filesystem::create_symlink("victim.txt", dir / "out.txt");
  if (::lchown((dir / "out.txt").c_str(), 65534, 65534) != 0 || ::geteuid() == 65534) {
    MESSAGE("skipped: cannot give the link to another user here (not root)");
    return;
  }
  CHECK_THROWS_WITH_AS(arapedit::check_atomic_write_target(dir / "out.txt"),
                       doctest::Contains("another user's symbolic link in a shared folder"), arapedit::IOError);
  CHECK_THROWS_AS(arapedit::write_file_atomically(dir / "out.txt", "x"), arapedit::IOError);
  CHECK_FALSE(std::filesystem::exists(dir / "victim.txt"));
  // Ours, it is followed as anywhere else.
  REQUIRE(::lchown((dir / "out.txt").c_str(), ::geteuid(), ::getegid()) == 0);
  arapedit::write_file_atomically(dir / "out.txt", "through");
  CHECK(arapedit::test::read_file_bytes(dir / "victim.txt") == "through");
}

TEST_CASE("a name near the folder's limit is written (its temporary's name is cut); one past it is refused first") {
  auto dir = arapedit::test::scratch_dir("atomic_long_name");
  const std::string longest(251, 'a');  // + ".obj" = 255 bytes, the usual limit
  arapedit::write_file_atomically(dir / (longest + ".obj"), "long");
  CHECK(arapedit::test::read_file_bytes(dir / (longest + ".obj")) == "long");
  CHECK(listing(dir) == std::vector<std::string>{longest + ".obj"});
  const auto too_long = dir / (std::string(252, 'b') + ".obj");
  CHECK_THROWS_WITH_AS(arapedit::check_atomic_write_target(too_long),
                       doctest::Contains("the file name is 256 bytes; the folder"), arapedit::IOError);
  // Through a link the check sees where the write goes: a dangling link into no folder.
  std::filesystem::create_symlink("no-such-folder/x.obj", dir / "dangling.obj");
  CHECK_THROWS_WITH_AS(arapedit::check_atomic_write_target(dir / "dangling.obj"), doctest::Contains("does not exist"),
                       arapedit::IOError);
  std::filesystem::create_symlink("loop-b.obj", dir / "loop-a.obj");
  std::filesystem::create_symlink("loop-a.obj", dir / "loop-b.obj");
  CHECK_THROWS_WITH_AS(arapedit::check_atomic_write_target(dir / "loop-a.obj"),
                       doctest::Contains("a loop of symbolic links"), arapedit::IOError);
}

TEST_CASE("a killed writer's old temporary is removed by the next write of that file; others stay") {
  auto dir = arapedit::test::scratch_dir("atomic_stale");
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);  // its PID now names no process
  const std::string stale = ".out.obj.tmp-" + std::to_string(child) + "-0-123";
  const std::string live = ".out.obj.tmp-" + std::to_string(::getppid()) + "-0-456";  // a running process
  const std::string other = ".other.obj.tmp-" + std::to_string(child) + "-0-789";     // another file's
  const std::string recent = ".out.obj.tmp-" + std::to_string(child) + "-1-321";      // written a minute ago
  const std::string shaped = ".out.obj.tmp-" + std::to_string(child) + ".obj";        // not our suffix: a user's
  const auto long_ago = std::filesystem::file_time_type::clock::now() - std::chrono::hours(1);
  for (const auto& name : {stale, live, other, recent, shaped}) {
    std::ofstream(dir / name) << "partial";
    if (name != recent) std::filesystem::last_write_time(dir / name, long_ago);
  }
  std::filesystem::last_write_time(dir / recent, std::filesystem::file_time_type::clock::now() - std::chrono::minutes(1));
  arapedit::write_file_atomically(dir / "out.obj", "whole");
  // Kept: a running process's (it may be writing), another file's, one too recent (a writer on
  // another host or PID namespace looks dead from here), a name not of our making.
  std::vector<std::string> kept{other, live, recent, shaped, "out.obj"};
  std::sort(kept.begin(), kept.end());
  CHECK(listing(dir) == kept);
}

TEST_CASE("a new file gets 0666 less the umask, as any program's output") {
  auto dir = arapedit::test::scratch_dir("atomic_umask");
  const mode_t before = ::umask(077);  // tests run one at a time: the process-wide mask is ours
  arapedit::write_file_atomically(dir / "private.txt", "1");
  ::umask(022);
  arapedit::write_file_atomically(dir / "shared.txt", "1");
  ::umask(before);
  struct stat st {};
  REQUIRE(::stat((dir / "private.txt").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0600);
  REQUIRE(::stat((dir / "shared.txt").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0644);
}

TEST_CASE("atomic write errors name the path and the OS error") {
  auto dir = arapedit::test::scratch_dir("atomic_errors");
  std::string msg;
  try {
    arapedit::write_file_atomically(dir / "missing" / "x.txt", "data");
  } catch (const arapedit::IOError& e) {
    msg = e.what();
  }
  // In the user's terms: the folder is missing (not "cannot create a temporary file").
  CHECK(msg == (dir / "missing" / "x.txt").string() + ": the folder " + (dir / "missing").string() + " does not exist");

  if (::geteuid() != 0) {  // root writes anywhere
    std::filesystem::create_directories(dir / "locked");
    std::filesystem::permissions(dir / "locked", std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    CHECK_THROWS_WITH_AS(arapedit::write_file_atomically(dir / "locked" / "x.txt", "data"),
                         ((dir / "locked" / "x.txt").string() + ": cannot write in the folder " +
                          (dir / "locked").string() + ": Permission denied")
                             .c_str(),
                         arapedit::IOError);
    std::filesystem::permissions(dir / "locked", std::filesystem::perms::owner_all);
  }

  std::filesystem::create_directories(dir / "folder");
  CHECK_THROWS_WITH_AS(arapedit::write_file_atomically(dir / "folder", "data"),
                       ((dir / "folder").string() + ": is a directory").c_str(), arapedit::IOError);
}

TEST_CASE("check_atomic_write_target refuses, before any work, what the write would refuse, in its words") {
  auto dir = arapedit::test::scratch_dir("atomic_target");
  const auto refused = [](const std::filesystem::path& target, const std::string& expected) {
    CHECK_THROWS_WITH_AS(arapedit::check_atomic_write_target(target), expected.c_str(), arapedit::IOError);
  };
  arapedit::check_atomic_write_target(dir / "new.txt");  // a new file in a writable folder: fine
  CHECK_FALSE(std::filesystem::exists(dir / "new.txt"));  // and nothing is created
  refused(dir / "missing" / "x.txt",
          (dir / "missing" / "x.txt").string() + ": the folder " + (dir / "missing").string() + " does not exist");
  std::ofstream(dir / "plain") << "a file";
  refused(dir / "plain" / "x.txt",
          (dir / "plain" / "x.txt").string() + ": " + (dir / "plain").string() + " is not a folder (a file is in the way)");
  std::filesystem::create_directories(dir / "folder");
  refused(dir / "folder", (dir / "folder").string() + ": is a directory");
  if (::geteuid() != 0) {  // root writes anywhere
    std::filesystem::create_directories(dir / "locked");
    std::filesystem::permissions(dir / "locked", std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    refused(dir / "locked" / "x.txt", (dir / "locked" / "x.txt").string() + ": cannot write in the folder " +
                                          (dir / "locked").string() + ": Permission denied");
    std::filesystem::permissions(dir / "locked", std::filesystem::perms::owner_all);
  }
}
