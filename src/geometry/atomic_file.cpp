#include "geometry/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <string_view>

#include "geometry/errors.h"
#include "geometry/file_reading.h"

namespace arapedit {
namespace {

std::atomic<std::size_t> g_fail_after_bytes{0};

/// State behind the FILE* handed to `produce`: fopencookie lets us count bytes for the test
/// hook and report the real errno of write(2).
struct Sink {
  int fd = -1;
  std::size_t written = 0;
  std::size_t fail_after = 0;  // 0 = never
  int error = 0;               // first errno seen
};

ssize_t sink_write(void* cookie, const char* buf, size_t size) {
  auto* s = static_cast<Sink*>(cookie);
  if (s->error) {
    errno = s->error;
    return -1;
  }
  std::size_t done = 0;
  while (done < size) {
    std::size_t chunk = size - done;
    if (s->fail_after) {
      if (s->written >= s->fail_after) {
        s->error = ENOSPC;
        errno = ENOSPC;
        return done > 0 ? static_cast<ssize_t>(done) : -1;
      }
      chunk = std::min(chunk, s->fail_after - s->written);
    }
    ssize_t n = ::write(s->fd, buf + done, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      s->error = errno;
      return done > 0 ? static_cast<ssize_t>(done) : -1;
    }
    done += static_cast<std::size_t>(n);
    s->written += static_cast<std::size_t>(n);
  }
  return static_cast<ssize_t>(done);
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int err) {
  throw IOError(path.string() + ": " + what + ": " + std::strerror(err));
}

std::string unique_suffix() {
  static std::atomic<unsigned> counter{0};
  std::random_device rd;
  return std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + std::to_string(rd());
}

// The longest file name the folder takes (255 on the usual file systems).
std::size_t longest_name_in(const std::filesystem::path& dir) {
  const long n = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  return n > 0 ? static_cast<std::size_t>(n) : 255;
}

// ".NAME.tmp-" for the temporaries of `name`, NAME cut where the whole name with its unique
// suffix (at most ~40 bytes) would pass the folder's limit: an output name near the limit is
// valid, and its temporary must be too.
constexpr std::size_t kLongestUniqueSuffix = 48;
std::string temporary_prefix(const std::string& name, std::size_t longest_name) {
  std::size_t room = longest_name > kLongestUniqueSuffix + 6 ? longest_name - kLongestUniqueSuffix - 6 : 1;
  // Cut between characters, not inside a UTF-8 sequence (strict file systems refuse the half).
  if (room < name.size())
    while (room > 1 && (static_cast<unsigned char>(name[room]) & 0xC0) == 0x80) --room;
  std::string prefix = ".";  // by append: GCC 12 warns falsely (-Wrestrict) on operator+
  prefix.append(name, 0, room).append(".tmp-");
  return prefix;
}

// Whether `rest` is "PID-COUNT-RANDOM", the unique suffix's shape, and its PID.
bool unique_suffix_pid(std::string_view rest, long long& pid) {
  int fields = 0;
  for (std::size_t i = 0; i < rest.size(); ++fields) {
    const std::size_t start = i;
    while (i < rest.size() && rest[i] >= '0' && rest[i] <= '9') ++i;
    if (i == start || i - start > 19) return false;
    if (fields == 0) pid = std::atoll(std::string(rest.substr(start, i - start)).c_str());
    if (i < rest.size() && (rest[i] != '-' || fields == 2)) return false;
    if (i < rest.size()) ++i;
  }
  return fields == 3;
}

// Temporaries a killed writer left beside `path`: ours by name (the prefix, then exactly the
// unique suffix's shape), their process gone, and untouched for ten minutes (a PID is only
// known dead on this host and in this PID namespace: a writer on another NFS client, or in a
// container, has its temporary kept while it writes). Removed, so a crash's leftovers do not
// pile up.
void remove_stale_temporaries(const std::filesystem::path& dir, const std::string& prefix) {
  constexpr auto kStaleAfter = std::chrono::minutes(10);
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    long long pid = 0;
    if (!entry.starts_with(prefix) || !unique_suffix_pid(std::string_view(entry).substr(prefix.size()), pid)) continue;
    if (pid <= 0 || pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code e;
    if (!it->is_regular_file(e)) continue;
    const auto modified = std::filesystem::last_write_time(it->path(), e);
    if (e || std::filesystem::file_time_type::clock::now() - modified < kStaleAfter) continue;
    std::filesystem::remove(it->path(), e);
  }
}

// The file a chain of symbolic links ends at, dangling or not: a save through a link writes
// the file it names (std::filesystem's canonical forms leave a dangling link itself).
// Followed by hand, so the kernel's protected_symlinks rule is applied here as it would be: a
// link in a sticky, world-writable folder (/tmp) is not followed unless it is ours, or another
// user could point our output at our own files.
// \throw IOError for a loop (or a chain past the kernel's 40 links), or such a link.
std::filesystem::path final_link_target(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  std::error_code ec;
  for (int hop = 0; std::filesystem::is_symlink(p, ec); ++hop) {
    if (hop == 40) throw IOError(path.string() + ": a loop of symbolic links (or more than 40 of them)");
    struct stat link {}, folder {};
    const std::filesystem::path parent = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
    if (::lstat(p.c_str(), &link) == 0 && ::stat(parent.c_str(), &folder) == 0 && (folder.st_mode & S_ISVTX) &&
        (folder.st_mode & S_IWOTH) && link.st_uid != ::geteuid() && link.st_uid != folder.st_uid)
      throw IOError(path.string() + ": " + p.string() +
                    " is another user's symbolic link in a shared folder: not followed (name another file)");
    const std::filesystem::path target = std::filesystem::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return p;
}

// A file nobody may write (chmod a-w) is kept, as editors keep one: replacing it by rename
// would succeed (the folder is writable) and silently undo its protection. For another user
// access() answers as the kernel would for an open; root is refused too when no write bit is set.
void refuse_write_protected(const std::filesystem::path& requested, const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISDIR(st.st_mode)) return;
  // A FIFO or a device named as the output would be replaced by a file without a word (the
  // rename takes its name): another program reading the FIFO, say, would lose it.
  if (!S_ISREG(st.st_mode))
    throw IOError(requested.string() + ": " + special_file_kind(st.st_mode) +
                  ", not a regular file: not replaced; name a file");
  if ((st.st_mode & 0222) != 0 && ::access(path.c_str(), W_OK) == 0) return;
  char mode[8];
  std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
  throw IOError(requested.string() + ": is write-protected (mode " + mode +
                "): not replaced; make it writable or name another file");
}

}  // namespace

void check_atomic_write_target(const std::filesystem::path& requested) {
  if (requested.filename().empty()) throw IOError(requested.string() + ": not a file name");
  // Where the write goes: a link's target (its folder, its name's length).
  const std::filesystem::path path = final_link_target(requested);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IOError(path.string() + ": is a directory");
  refuse_write_protected(requested, path);
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) throw IOError(path.string() + ": the folder " + dir.string() + " does not exist");
    fail(path, "cannot write in the folder " + dir.string(), errno);
  }
  if (!S_ISDIR(st.st_mode)) throw IOError(path.string() + ": " + dir.string() + " is not a folder (a file is in the way)");
  const std::size_t name_bytes = path.filename().string().size(), longest = longest_name_in(dir);
  if (name_bytes > longest)
    throw IOError(path.string() + ": the file name is " + std::to_string(name_bytes) + " bytes; the folder " +
                  dir.string() + " allows at most " + std::to_string(longest));
  // The temporary file is created there, so the folder itself must be writable (a read-only
  // mount answers EROFS here as well).
  if (::access(dir.c_str(), W_OK | X_OK) != 0) fail(path, "cannot write in the folder " + dir.string(), errno);
}

void set_atomic_write_failure_after_bytes_for_testing(std::size_t bytes) { g_fail_after_bytes = bytes; }

void write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
  write_file_atomically(path, [&](std::FILE* f) {
    if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) {
      int err = errno;
      throw IOError(path.string() + ": write failed: " + std::strerror(err ? err : EIO));
    }
  });
}

void write_file_atomically(const std::filesystem::path& requested,
                           const std::function<void(std::FILE*)>& produce) {
  // Replace the file a symlink points to, not the link itself.
  const std::filesystem::path path = final_link_target(requested);
  if (path.filename().empty()) throw IOError(requested.string() + ": not a file name");
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  const std::string prefix = temporary_prefix(path.filename().string(), longest_name_in(dir));
  remove_stale_temporaries(dir, prefix);

  // Keep the permissions of the file we replace (new files get 0666 & ~umask).
  mode_t mode = 0;
  struct stat old_st {};
  bool had_old = ::stat(path.c_str(), &old_st) == 0;
  if (had_old) {
    if (S_ISDIR(old_st.st_mode)) throw IOError(requested.string() + ": is a directory");
    refuse_write_protected(requested, path);
    mode = old_st.st_mode & 07777;
  }

  std::filesystem::path temp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    std::string name = prefix;  // built by append: GCC 12 warns falsely (-Wrestrict) on operator+
    name.append(unique_suffix());
    temp = dir / name;
    // A new file is created 0666 and the kernel applies the umask (fchmod would not); a
    // replaced one starts private and takes the old file's mode below.
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, had_old ? 0600 : 0666);
    if (fd < 0 && errno != EEXIST) {
      // Said in the user's terms: the file goes into that folder (the temporary is ours).
      if (errno == ENOENT) throw IOError(requested.string() + ": the folder " + dir.string() + " does not exist");
      if (errno == ENOTDIR) throw IOError(requested.string() + ": " + dir.string() + " is not a folder (a file is in the way)");
      fail(requested, "cannot write in the folder " + dir.string(), errno);
    }
  }
  if (fd < 0) fail(requested, "cannot write in the folder " + dir.string(), EEXIST);

  Sink sink;
  sink.fd = fd;
  sink.fail_after = g_fail_after_bytes.load();
  cookie_io_functions_t io{};
  io.write = sink_write;
  std::FILE* f = ::fopencookie(&sink, "w", io);
  auto discard = [&] {
    if (f) std::fclose(f);
    f = nullptr;
    if (fd >= 0) ::close(fd);
    fd = -1;
    ::unlink(temp.c_str());
  };
  if (!f) {
    int err = errno;
    discard();
    fail(requested, "cannot open a stream", err);
  }
  std::setvbuf(f, nullptr, _IOFBF, 1 << 16);

  try {
    produce(f);
  } catch (...) {
    discard();
    throw;
  }
  if (std::fflush(f) != 0 || std::ferror(f) || sink.error) {
    int err = sink.error ? sink.error : (errno ? errno : EIO);
    discard();
    fail(requested, "write failed", err);
  }
  std::fclose(f);  // the cookie stream does not own fd
  f = nullptr;
  if ((had_old && ::fchmod(fd, mode) != 0) || ::fsync(fd) != 0) {
    int err = errno;
    discard();
    fail(requested, "cannot sync the temporary file", err);
  }
  if (::close(fd) != 0) {
    int err = errno;
    fd = -1;
    discard();
    fail(requested, "cannot close the temporary file", err);
  }
  fd = -1;
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    int err = errno;
    discard();
    fail(requested, had_old ? "cannot replace the file" : "cannot create the file", err);
  }
  // Make the rename itself durable.
  int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace arapedit
