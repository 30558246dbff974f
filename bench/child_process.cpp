#include "bench/child_process.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fcntl.h>
#include <malloc.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace arapedit::bench {
namespace {

// Frame: kind (1 byte), header size (u64), payload size (u64), then the payload bytes.
constexpr char kInput = 'I', kRequest = 'Q', kReply = 'A', kResult = 'R', kError = 'E';
constexpr int kCannotStart = 127;  // the started process's exit code when exec fails

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

/// Reads exactly `size` bytes; false on end of file or error.
bool read_all(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool write_frame(int fd, char kind, const std::vector<char>& header, const void* data = nullptr,
                 std::size_t size = 0) {
  const std::uint64_t header_size = header.size(), total = header.size() + size;
  return write_all(fd, &kind, 1) && write_all(fd, &header_size, sizeof header_size) &&
         write_all(fd, &total, sizeof total) && write_all(fd, header.data(), header.size()) &&
         (size == 0 || write_all(fd, data, size));
}

bool read_frame(int fd, char& kind, std::uint64_t& header_size, std::vector<char>& payload) {
  std::uint64_t total = 0;
  if (!read_all(fd, &kind, 1) || !read_all(fd, &header_size, sizeof header_size) ||
      !read_all(fd, &total, sizeof total)) {
    return false;
  }
  payload.resize(total);
  return total == 0 || read_all(fd, payload.data(), total);
}

long long status_field_bytes(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t len = std::strlen(field);
  while (std::getline(in, line)) {
    if (line.compare(0, len, field) == 0 && line.size() > len && line[len] == ':') {
      return std::stoll(line.substr(len + 1)) * 1024;  // reported in kB
    }
  }
  return 0;
}

/// Resets VmHWM to the current RSS (Linux ≥ 4.0). False when not permitted.
bool reset_peak_rss() {
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (!f) return false;
  const bool ok = std::fputs("5", f) >= 0;
  return std::fclose(f) == 0 && ok;
}

/// Runs the body, sends its result (with the memory figures) or its exception's text.
/// Returns the exit code.
int run_and_report(const std::function<std::vector<char>(ChildChannel&)>& body, int to_parent, int from_parent) {
  ChildChannel channel(to_parent, from_parent);
  try {
    channel.start_measuring();
    std::vector<char> result = body(channel);
    ByteWriter header;
    header.put_i64(channel.baseline_rss());
    header.put_i64(channel.marked_peak() > 0 ? channel.marked_peak() : peak_rss_bytes());
    header.put_i64(channel.peak_reset() ? 1 : 0);
    return write_frame(to_parent, kResult, header.bytes(), result.data(), result.size()) ? 0 : 1;
  } catch (const std::exception& e) {
    ByteWriter w;
    w.put_string(e.what());
    write_frame(to_parent, kError, w.bytes());
  } catch (...) {
    ByteWriter w;
    w.put_string("unknown exception");
    write_frame(to_parent, kError, w.bytes());
  }
  return 1;
}

/// Moves `fd` to `target` (dup2 clears close-on-exec). Safe between fork and exec.
bool move_fd(int fd, int target) { return ::dup2(fd, target) == target && ::close(fd) == 0; }

}  // namespace

void ByteWriter::put_raw(const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  bytes_.insert(bytes_.end(), p, p + size);
}
void ByteWriter::put_i64(std::int64_t v) { put_raw(&v, sizeof v); }
void ByteWriter::put_f64(double v) { put_raw(&v, sizeof v); }
void ByteWriter::put_string(const std::string& s) {
  put_i64(static_cast<std::int64_t>(s.size()));
  put_raw(s.data(), s.size());
}
void ByteWriter::put_doubles(const std::vector<double>& v) {
  put_i64(static_cast<std::int64_t>(v.size()));
  put_raw(v.data(), v.size() * sizeof(double));
}
void ByteWriter::put_ints(const std::vector<int>& v) {
  put_i64(static_cast<std::int64_t>(v.size()));
  put_raw(v.data(), v.size() * sizeof(int));
}
void ByteWriter::put_int_matrix(const Eigen::MatrixX3i& m) {
  put_i64(static_cast<std::int64_t>(m.rows()));
  put_raw(m.data(), static_cast<std::size_t>(m.size()) * sizeof(int));
}
void ByteWriter::put_matrix(const Eigen::MatrixX3d& m) {
  put_i64(static_cast<std::int64_t>(m.rows()));
  put_raw(m.data(), static_cast<std::size_t>(m.size()) * sizeof(double));
}

void ByteReader::get_raw(void* data, std::size_t size) {
  if (size > bytes_.size() - offset_) throw std::runtime_error("bench: truncated message from a peer");
  std::memcpy(data, bytes_.data() + offset_, size);
  offset_ += size;
}
std::int64_t ByteReader::get_i64() {
  std::int64_t v = 0;
  get_raw(&v, sizeof v);
  return v;
}
double ByteReader::get_f64() {
  double v = 0;
  get_raw(&v, sizeof v);
  return v;
}
std::string ByteReader::get_string() {
  const std::size_t n = get_count(1);
  std::string s(bytes_.data() + offset_, n);
  offset_ += n;
  return s;
}

// An element count from the message, checked against the bytes left before any product of it
// is formed (a bogus count must not wrap around).
std::size_t ByteReader::get_count(std::size_t element_size) {
  const std::int64_t n = get_i64();
  if (n < 0 || static_cast<std::uint64_t>(n) > (bytes_.size() - offset_) / element_size)
    throw std::runtime_error("bench: truncated message from a peer");
  return static_cast<std::size_t>(n);
}
template <class T>
std::vector<T> ByteReader::get_vector() {
  std::vector<T> v(get_count(sizeof(T)));
  get_raw(v.data(), v.size() * sizeof(T));
  return v;
}
template <class Matrix>
Matrix ByteReader::get_rows3() {
  using Scalar = typename Matrix::Scalar;
  Matrix m(static_cast<Eigen::Index>(get_count(3 * sizeof(Scalar))), 3);
  get_raw(m.data(), static_cast<std::size_t>(m.size()) * sizeof(Scalar));
  return m;
}
std::vector<double> ByteReader::get_doubles() { return get_vector<double>(); }
std::vector<int> ByteReader::get_ints() { return get_vector<int>(); }
Eigen::MatrixX3i ByteReader::get_int_matrix() { return get_rows3<Eigen::MatrixX3i>(); }
Eigen::MatrixX3d ByteReader::get_matrix() { return get_rows3<Eigen::MatrixX3d>(); }

std::vector<char> ChildChannel::request(const std::vector<char>& header, const void* data,
                                        std::size_t size) {
  if (!write_frame(to_parent_, kRequest, header, data, size)) {
    throw std::runtime_error("bench: the parent process stopped listening");
  }
  char kind = 0;
  std::uint64_t header_size = 0;
  std::vector<char> reply;
  if (!read_frame(from_parent_, kind, header_size, reply) || kind != kReply) {
    throw std::runtime_error("bench: no reply from the parent process");
  }
  return reply;
}

void ChildChannel::mark_peak() { marked_peak_ = peak_rss_bytes(); }

void ChildChannel::start_measuring() {
  // Freed memory back to the system first: pages the body reuses from the heap (the encoded
  // input it has decoded, say) would otherwise never raise the peak, and the peer's memory
  // would be under-counted by their size.
  ::malloc_trim(0);
  peak_reset_ = reset_peak_rss();
  baseline_rss_ = current_rss_bytes();
}

long long current_rss_bytes() { return status_field_bytes("VmRSS"); }
long long peak_rss_bytes() { return status_field_bytes("VmHWM"); }

ChildOutcome run_in_new_process(const std::vector<std::string>& argv, const std::vector<char>& input,
                                const RequestHandler& serve) {
  if (argv.empty()) throw std::runtime_error("bench: no program to start");
  std::vector<char*> args;  // built before the fork: the child only calls exec-safe functions
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int up[2], down[2];  // up: child → parent, down: parent → child
  if (::pipe(up) != 0) throw std::runtime_error(std::string("bench: pipe: ") + std::strerror(errno));
  if (::pipe(down) != 0) {
    ::close(up[0]);
    ::close(up[1]);
    throw std::runtime_error(std::string("bench: pipe: ") + std::strerror(errno));
  }
  std::fflush(nullptr);  // the parent's pending output before anything the child prints
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {up[0], up[1], down[0], down[1]}) ::close(fd);
    throw std::runtime_error(std::string("bench: fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(up[0]);
    ::close(down[1]);
    // Out of the way of the target numbers first, so neither end lands on the other's target.
    const int to_parent = ::fcntl(up[1], F_DUPFD, 10), from_parent = ::fcntl(down[0], F_DUPFD, 10);
    if (to_parent < 0 || from_parent < 0) ::_exit(kCannotStart);
    ::close(up[1]);
    ::close(down[0]);
    if (!move_fd(to_parent, kPeerToParentFd) || !move_fd(from_parent, kPeerFromParentFd)) ::_exit(kCannotStart);
    ::close_range(kPeerFromParentFd + 1, ~0u, 0);  // nothing else of the parent's (files, sockets)
    ::execv(args[0], args.data());
    ::_exit(kCannotStart);
  }
  ::close(up[1]);
  ::close(down[0]);
  // A child that dies mid-request must not kill the parent with SIGPIPE.
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);

  ChildOutcome outcome;
  bool killed = false;
  char kind = 0;
  std::uint64_t header_size = 0;
  std::vector<char> payload;
  // A child that cannot start never reads: the failed write (EPIPE) ends the exchange.
  const bool sent = write_frame(down[1], kInput, input);
  while (sent && read_frame(up[0], kind, header_size, payload)) {
    if (kind == kRequest) {
      std::vector<char> reply;
      try {
        if (!serve) throw std::runtime_error("no request handler");
        reply = serve(payload, static_cast<std::size_t>(header_size));
      } catch (const std::exception& e) {
        outcome.error = std::string("bench: answering the peer failed: ") + e.what();
        ::kill(pid, SIGKILL);  // our own child, which is blocked waiting for the reply
        killed = true;
        break;
      }
      if (!write_frame(down[1], kReply, reply)) break;
    } else if (kind == kResult) {
      std::vector<char> header(payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(header_size));
      ByteReader r(header);
      outcome.baseline_rss_bytes = r.get_i64();
      outcome.peak_rss_bytes = r.get_i64();
      outcome.peak_reset = r.get_i64() != 0;
      outcome.result.assign(payload.begin() + static_cast<std::ptrdiff_t>(header_size), payload.end());
      outcome.ok = true;
    } else if (kind == kError) {
      ByteReader r(payload);
      outcome.error = r.get_string();
    }
  }
  ::close(up[0]);
  ::close(down[1]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ::sigaction(SIGPIPE, &previous, nullptr);
  if (!outcome.ok && outcome.error.empty()) {
    if (WIFSIGNALED(status)) {
      outcome.error = "the peer process was killed by signal " + std::to_string(WTERMSIG(status)) +
                      (WTERMSIG(status) == SIGKILL && !killed ? " (out of memory?)" : "");
    } else if (WEXITSTATUS(status) == kCannotStart) {
      outcome.error = "the peer process could not be started (" + argv[0] + ")";
    } else {
      outcome.error = "the peer process exited with status " + std::to_string(WEXITSTATUS(status)) +
                      " without a result";
    }
  }
  return outcome;
}

int run_as_new_process(const std::function<std::vector<char>(std::vector<char>& input, ChildChannel&)>& body) {
  // A crash must end this process and reach the parent as a signal, not run handlers.
  for (const int sig : {SIGABRT, SIGSEGV, SIGFPE, SIGILL, SIGBUS}) std::signal(sig, SIG_DFL);
  char kind = 0;
  std::uint64_t header_size = 0;
  std::vector<char> input;
  if (!read_frame(kPeerFromParentFd, kind, header_size, input) || kind != kInput) {
    std::fprintf(stderr, "arapedit: a peer process needs its input from the benchmark on fd %d\n",
                 kPeerFromParentFd);
    return 2;
  }
  return run_and_report([&](ChildChannel& channel) { return body(input, channel); }, kPeerToParentFd,
                        kPeerFromParentFd);
}

}  // namespace arapedit::bench
