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
  return {session, directory / (stem + ".mesh.obj"), pose_path_for(session), directory / (stem + ".lock")};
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
  std::filesystem::remove(files.mesh, ec);
  std::filesystem::remove(files.pose, ec);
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
  job.session.mesh_path = std::filesystem::absolute(copy_mesh ? files_.mesh : session.mesh_path);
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
    // the last recovery stays restorable. (An I/O failure part-way, a full disk, can leave a
    // mesh copy or pose newer than the session: its restore then names the mismatch, or
    // solves from rest, where removing the files had left nothing.)
    job.session.pose.reset();
    check_session_savable(files_.session, job.session);
    std::filesystem::create_directories(files_.session.parent_path());
    if (job.copy_mesh && (copied_mesh_ != job.rest.get() || !std::filesystem::exists(files_.mesh))) {
      write_mesh(files_.mesh, *job.rest);
      copied_mesh_ = job.rest.get();
    }
    // The pose before the session that names it, as a save does; none for the rest pose.
    const bool posed = job.pose && job.rest && is_saved_pose(*job.pose, job.rest->V);
    if (posed) {
      if (job.pose != pose_on_disk_ || !std::filesystem::exists(files_.pose)) {
        pose_on_disk_.reset();  // until the new one is whole
        write_pose_file(files_.pose, *job.pose);
        pose_on_disk_ = job.pose;
        pose_on_disk_hash_ = pose_hash(*job.pose);
      }
      job.session.pose =
          SessionPose{std::filesystem::absolute(files_.pose), pose_on_disk_hash_, job.pose_converged, job.pose_energy};
    }
    save_session(files_.session, job.session);
    return {};
  } catch (const std::exception& e) {
    return {e.what()};
  }
}

std::optional<std::string> Autosaver::take_error() {
  std::optional<WriteOutcome> outcome = writer_.take();
  if (!outcome || outcome->error.empty()) return std::nullopt;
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
  written_pose_.reset();
  holds_work_ = false;
  if (writer_.wait_idle(std::chrono::milliseconds(0))) {  // the helper's state, while it is idle
    copied_mesh_ = nullptr;
    pose_on_disk_.reset();
  }
}

}  // namespace arapedit::ui
