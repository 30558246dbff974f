#include "ui/recovery.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <system_error>

#include "geometry/errors.h"
#include "geometry/file_reading.h"
#include "geometry/mesh_io.h"
#include "session/fnv1a_hash.h"
#include "session/session_pose.h"

namespace arapedit::ui {

namespace {

std::uint64_t fnv1a(const std::string& text) {
  Fnv1a64 h;
  for (const unsigned char c : text) h.add(c, 1);
  return h.state;
}

std::string sanitise(const std::string& name) {
  std::string out;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    out += (std::isalnum(u) || c == '-' || c == '_') ? c : '_';
    if (out.size() >= 40) break;
  }
  return out.empty() ? std::string("untitled") : out;
}

}  // namespace

std::optional<std::filesystem::path> default_state_directory() {
  if (const char* xdg = std::getenv("XDG_STATE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::filesystem::path(xdg) / "arapedit";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::filesystem::path(home) / ".local" / "state" / "arapedit";
  }
  return std::nullopt;
}

RecoveryFiles recovery_files_for(const std::filesystem::path& directory,
                                 const std::string& document_key,
                                 const std::string& display_name) {
  const std::string stem = "recovery-" + sanitise(display_name) + "-" + hex64(fnv1a(document_key)).substr(0, 12);
  const std::filesystem::path session = directory / (stem + ".session.json");
  return {session,
          directory / (stem + ".mesh.obj"),
          pose_path_for(session),
          directory / (stem + ".lock"),
          directory / (stem + ".2.mesh.obj"),
          directory / (stem + ".2.pose")};
}

bool RecoveryFiles::is_mesh_copy(const std::filesystem::path& path) const {
  std::error_code ec;
  for (int slot = 0; slot < 2; ++slot)
    if (std::filesystem::equivalent(path, mesh_slot(slot), ec)) return true;
  return false;
}

std::optional<RecoveryCandidate> find_recovery(
    const RecoveryFiles& files, const std::optional<std::filesystem::path>& document) {
  std::error_code ec;
  const auto recovery_time = std::filesystem::last_write_time(files.session, ec);
  if (ec) return std::nullopt;
  if (document) {
    const auto document_time = std::filesystem::last_write_time(*document, ec);
    if (!ec && document_time >= recovery_time) return std::nullopt;  // saved since
  }
  RecoveryCandidate candidate;
  candidate.files = files;
  // file_clock → system_clock through the two clocks' current times (clock_cast is missing in
  // GCC 12's library); off by at most the microseconds between the two now() calls.
  const auto system_time = std::chrono::system_clock::now() +
                           std::chrono::duration_cast<std::chrono::system_clock::duration>(
                               recovery_time - std::filesystem::file_time_type::clock::now());
  const std::time_t t = std::chrono::system_clock::to_time_t(system_time);
  std::tm local{};
  localtime_r(&t, &local);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &local);
  candidate.modified_at = text;
  return candidate;
}

void remove_recovery(const RecoveryFiles& files) noexcept {
  std::error_code ec;
  std::filesystem::remove(files.session, ec);
  for (int slot = 0; slot < 2; ++slot) {
    std::filesystem::remove(files.mesh_slot(slot), ec);
    std::filesystem::remove(files.pose_slot(slot), ec);
  }
}

Autosaver::Autosaver(RecoveryFiles files, std::chrono::milliseconds interval)
    : files_(std::move(files)),
      interval_(interval),
      writer_([this](WriteJob& job) { return run_write(job); },
              {Superseded::deliver, {}, /*thread_nice=*/5}) {  // every failure is reported
  if (files_.lock.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(files_.lock.parent_path(), ec);
  // No lock (a read-only state folder, say) is no reason not to edit: carry on unlocked. The
  // holder removes the file when it releases it with nothing to recover, so a lock taken on a
  // file that was meanwhile unlinked (or replaced) locks nothing: then it is taken again.
  for (int attempt = 0; attempt < 10; ++attempt) {
    lock_fd_ = ::open(files_.lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (lock_fd_ < 0) return;
    if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      locked_elsewhere_ = errno == EWOULDBLOCK;
      ::close(lock_fd_);
      lock_fd_ = -1;
      return;
    }
    struct stat held {}, named {};
    if (::fstat(lock_fd_, &held) == 0 && ::stat(files_.lock.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino)
      return;  // the lock is on the file the name names
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
}

Autosaver::~Autosaver() {
  if (lock_fd_ < 0) return;
  // Nothing to recover (cleared or never written, no write under way): the lock file goes too,
  // unlinked while held (see the constructor), so a state folder does not gather one per
  // document ever opened.
  std::error_code ec;
  if (!holds_work_ && !writer_.busy() && !std::filesystem::exists(files_.session, ec) && !ec)
    ::unlink(files_.lock.c_str());
  ::close(lock_fd_);  // releases the lock
}

void Autosaver::note_change(std::uint64_t change_count, Clock::time_point now) {
  if (change_count != seen_count_) {
    if (seen_count_ == saved_count_) first_change_ = now;  // the first unsaved change
    seen_count_ = change_count;
  }
}

bool Autosaver::due(std::uint64_t change_count, Clock::time_point now) const {
  if (locked_elsewhere_ || change_count == saved_count_) return false;
  const Clock::time_point since = std::max(first_change_, last_write_);
  return now - since >= interval_;
}

bool Autosaver::pose_due(const std::shared_ptr<const Eigen::MatrixX3d>& pose, Clock::time_point now,
                         bool pose_converged) const {
  return !locked_elsewhere_ && holds_work_ && saved_count_ == seen_count_ &&
         (pose != written_pose_ || (pose_converged && !written_converged_)) && now - last_write_ >= interval_;
}

void Autosaver::write(const Session& session, const std::shared_ptr<const Mesh>& rest, bool copy_mesh,
                      const std::shared_ptr<const Eigen::MatrixX3d>& pose, std::uint64_t change_count,
                      Clock::time_point now, bool pose_converged, double pose_energy) {
  if (locked_elsewhere_) return;  // the files are another editor's live work
  WriteJob job;
  job.session = session;
  if (!copy_mesh) job.session.mesh_path = std::filesystem::absolute(session.mesh_path);  // else the helper's slot
  job.rest = rest;
  job.copy_mesh = copy_mesh;
  job.pose = pose;
  job.pose_converged = pose_converged;
  job.pose_energy = pose_energy;
  writer_.submit(std::move(job));
  written_pose_ = pose;
  written_converged_ = pose_converged;
  holds_work_ = true;
  saved_count_ = change_count;
  last_write_ = now;
  ++writes_;
}

Autosaver::WriteOutcome Autosaver::run_write(WriteJob& job) {
  try {
    // A session that cannot be saved (a setting out of range) leaves the files as they were:
    // the last recovery stays restorable. So does an I/O failure part-way (a full disk): the
    // new mesh copy and pose go to the slots the session on disk does not name.
    job.session.pose.reset();
    check_session_savable(files_.session, job.session);
    std::error_code made;
    std::filesystem::create_directories(files_.session.parent_path(), made);
    if (made)  // in the user's words, not std::filesystem's ("cannot create directories: ...")
      throw IOError("cannot make the recovery folder " + files_.session.parent_path().string() + ": " +
                    made.message() + " (--state-dir names the folder it goes in)");
    learn_named_slots();
    const int mesh_slot = job.copy_mesh ? write_mesh_slot(job.rest) : -1;
    if (mesh_slot >= 0) job.session.mesh_path = std::filesystem::absolute(files_.mesh_slot(mesh_slot));
    // The pose before the session that names it, as a save does; none for the rest pose.
    const bool posed = job.pose && job.rest && is_saved_pose(*job.pose, job.rest->V);
    const int pose_slot = posed ? write_pose_slot(job.pose) : -1;
    if (pose_slot >= 0)
      job.session.pose = SessionPose{std::filesystem::absolute(files_.pose_slot(pose_slot)),
                                     pose_hash_in_slot_[pose_slot], job.pose_converged, job.pose_energy};
    save_session(files_.session, job.session);
    named_mesh_slot_ = mesh_slot;
    named_pose_slot_ = pose_slot;
    remove_stale_slots(mesh_slot, pose_slot);
    completed_writes_.fetch_add(1, std::memory_order_relaxed);
    return {};
  } catch (const std::exception& e) {
    return {e.what()};
  }
}

// Once per autosaver: a recovery session left by an earlier run (restored, or offered and not
// yet answered) names slots this one must not write over first.
void Autosaver::learn_named_slots() {
  if (slots_known_) return;
  slots_known_ = true;
  std::error_code ec;
  if (!std::filesystem::exists(files_.session, ec)) return;
  try {
    const Session on_disk = read_session(files_.session);
    for (int slot = 0; slot < 2; ++slot) {
      if (std::filesystem::equivalent(on_disk.mesh_path, files_.mesh_slot(slot), ec)) named_mesh_slot_ = slot;
      if (on_disk.pose && std::filesystem::equivalent(on_disk.pose->path, files_.pose_slot(slot), ec))
        named_pose_slot_ = slot;
    }
  } catch (const std::exception&) {
    // Unreadable: it restores nothing either way, and is replaced by this write.
  }
}

int Autosaver::write_mesh_slot(const std::shared_ptr<const Mesh>& rest) {
  std::error_code ec;
  for (int slot = 0; slot < 2; ++slot)  // the copy is on disk already (the next write after a pose change)
    if (!mesh_in_slot_[slot].owner_before(rest) && !rest.owner_before(mesh_in_slot_[slot]) &&
        !mesh_in_slot_[slot].expired() && std::filesystem::exists(files_.mesh_slot(slot), ec))
      return slot;
  const int slot = named_mesh_slot_ == 0 ? 1 : 0;
  mesh_in_slot_[slot].reset();  // until the new one is whole
  write_mesh(files_.mesh_slot(slot), *rest);
  mesh_in_slot_[slot] = rest;
  return slot;
}

int Autosaver::write_pose_slot(const std::shared_ptr<const Eigen::MatrixX3d>& pose) {
  std::error_code ec;
  for (int slot = 0; slot < 2; ++slot)
    if (pose_in_slot_[slot] == pose && std::filesystem::exists(files_.pose_slot(slot), ec)) return slot;
  const int slot = named_pose_slot_ == 0 ? 1 : 0;
  pose_in_slot_[slot].reset();
  write_pose_file(files_.pose_slot(slot), *pose);
  pose_in_slot_[slot] = pose;
  pose_hash_in_slot_[slot] = pose_hash(*pose);
  return slot;
}

void Autosaver::remove_stale_slots(int mesh_slot, int pose_slot) {
  std::error_code ec;
  for (int slot = 0; slot < 2; ++slot) {
    if (slot != mesh_slot) {
      std::filesystem::remove(files_.mesh_slot(slot), ec);
      mesh_in_slot_[slot].reset();
    }
    if (slot != pose_slot) {
      std::filesystem::remove(files_.pose_slot(slot), ec);
      pose_in_slot_[slot].reset();
    }
  }
}

std::optional<std::string> Autosaver::take_error() {
  std::optional<WriteOutcome> outcome = writer_.take();
  if (!outcome) return std::nullopt;
  if (outcome->error.empty()) {
    failing_.reset();
    return std::nullopt;
  }
  failing_ = outcome->error;
  return outcome->error;
}

bool Autosaver::wait_written(std::chrono::milliseconds timeout) { return writer_.wait_idle(timeout); }

void Autosaver::clear(std::uint64_t change_count) noexcept {
  // A write finishing after the removal would bring the files back: none queued, none running.
  writer_.drop_queued();
  writer_.wait_idle(std::chrono::minutes(2));
  if (!locked_elsewhere_) remove_recovery(files_);  // else they are the other editor's
  forget(change_count);
}

void Autosaver::forget(std::uint64_t change_count) noexcept {
  saved_count_ = change_count;
  seen_count_ = change_count;
  failing_.reset();  // saved or opened afresh: the next write says whether autosaving works
  written_pose_.reset();
  holds_work_ = false;
  if (writer_.wait_idle(std::chrono::milliseconds(0))) {  // the helper's state, while it is idle
    slots_known_ = false;  // the files may be gone or another run's: learnt again at the next write
    named_mesh_slot_ = named_pose_slot_ = -1;
    for (int slot = 0; slot < 2; ++slot) {
      mesh_in_slot_[slot].reset();
      pose_in_slot_[slot].reset();
    }
  }
}

}  // namespace arapedit::ui
