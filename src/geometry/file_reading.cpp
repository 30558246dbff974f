#include "geometry/file_reading.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <new>
#include <stdexcept>

#include "geometry/errors.h"

namespace arapedit {
namespace {

// Closes the descriptor on every way out, a failed allocation included.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string special_file_kind(unsigned mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

std::string read_regular_file(const std::filesystem::path& path) { return read_regular_file(path, {}); }

void refuse_nul_bytes(std::string_view text, const std::string& name, const std::string& what) {
  const std::size_t nul = text.find('\0');
  if (nul == std::string_view::npos) return;
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
  throw InvalidInputError(name + ":" + std::to_string(line) + ": NUL byte: this is binary data, not " + what);
}

std::string read_regular_file(const std::filesystem::path& path,
                              const std::function<void(std::string_view first_bytes)>& check_start) {
  const std::string name = path.string();
  // O_NONBLOCK: opening a FIFO must not wait for a writer before fstat can refuse it.
  const FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) {
    const int err = errno;
    if (err == ENOENT) throw IOError(name + ": no such file");
    throw IOError(name + ": cannot open: " + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw IOError(name + ": cannot stat: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw IOError(name + ": is a directory");
  if (!S_ISREG(st.st_mode)) throw IOError(name + ": " + special_file_kind(st.st_mode) + ", not a file: only regular files are read");
  // A regular file reads as it would have without the flag (blocking), on every file system.
  const int flags = ::fcntl(fd.get(), F_GETFL);
  if (flags >= 0) (void)::fcntl(fd.get(), F_SETFL, flags & ~O_NONBLOCK);
  if (check_start) {
    char head[1 << 16];
    ssize_t n = 0;
    do {
      n = ::pread(fd.get(), head, sizeof(head), 0);
    } while (n < 0 && errno == EINTR);
    if (n < 0) throw IOError(name + ": read failed: " + std::strerror(errno));
    check_start(std::string_view(head, static_cast<std::size_t>(n)));
  }
  try {
    std::string data;
    // The size is a hint only (/proc files report 0): read until EOF.
    if (st.st_size > 0) data.reserve(static_cast<std::size_t>(st.st_size));
    char buf[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd.get(), buf, sizeof(buf));
      if (n < 0) {
        if (errno == EINTR) continue;
        throw IOError(name + ": read failed: " + std::strerror(errno));
      }
      if (n == 0) break;
      data.append(buf, static_cast<std::size_t>(n));
    }
    return data;
  } catch (const std::bad_alloc&) {
    throw IOError(name + ": too large to read into memory (" + std::to_string(st.st_size) + " bytes)");
  } catch (const std::length_error&) {
    throw IOError(name + ": too large to read into memory (" + std::to_string(st.st_size) + " bytes)");
  }
}

}  // namespace arapedit
