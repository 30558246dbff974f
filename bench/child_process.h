#pragma once
// Runs one benchmark peer in a process of its own so its peak memory and its page faults are
// its own: run_in_new_process starts a fresh program (fork + exec) and sends it its input
// through a pipe. Not a bare fork: a forked copy of a parent holding hundreds of MiB paid for
// copy-on-write and the parent's heap layout (arapedit's armadillo precompute took 114-143 ms
// in a forked child against 52-58 ms in a fresh process). The child resets its high-water mark
// (/proc/self/clear_refs "5") when its measurement starts, reports VmRSS then and VmHWM at the
// end, and the difference is what the peer allocated beyond its input. The child talks to the
// parent through a pair of pipes: it may send requests that the parent answers (the
// benchmark's energy judge), then sends its result and exits.
// Thread-safety: run_in_new_process from one thread at a time (it changes SIGPIPE's handling).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace arapedit::bench {

/// A growable byte buffer with typed appends, for messages between the two processes.
class ByteWriter {
 public:
  void put_i64(std::int64_t v);
  void put_f64(double v);
  void put_string(const std::string& s);
  void put_doubles(const std::vector<double>& v);
  void put_ints(const std::vector<int>& v);
  void put_int_matrix(const Eigen::MatrixX3i& m);  ///< rows, then column-major values
  void put_matrix(const Eigen::MatrixX3d& m);  ///< rows, then column-major values
  [[nodiscard]] const std::vector<char>& bytes() const { return bytes_; }
  std::vector<char>& bytes() { return bytes_; }

 private:
  void put_raw(const void* data, std::size_t size);
  std::vector<char> bytes_;
};

/// Reads what ByteWriter wrote, in the same order. \throw std::runtime_error when truncated.
class ByteReader {
 public:
  explicit ByteReader(const std::vector<char>& bytes) : bytes_(bytes) {}
  std::int64_t get_i64();
  double get_f64();
  std::string get_string();
  std::vector<double> get_doubles();
  std::vector<int> get_ints();
  Eigen::MatrixX3i get_int_matrix();
  [[nodiscard]] bool at_end() const { return offset_ == bytes_.size(); }
  Eigen::MatrixX3d get_matrix();

 private:
  void get_raw(void* data, std::size_t size);
  std::size_t get_count(std::size_t element_size);
  template <class T>
  std::vector<T> get_vector();
  template <class Matrix>
  Matrix get_rows3();
  const std::vector<char>& bytes_;
  std::size_t offset_ = 0;
};

/// The child's side of the pipes.
class ChildChannel {
 public:
  ChildChannel(int to_parent, int from_parent) : to_parent_(to_parent), from_parent_(from_parent) {}
  /// Sends a request (header bytes followed by `size` raw bytes at `data`, which avoids copying
  /// a large pose) and blocks until the parent's reply arrives.
  std::vector<char> request(const std::vector<char>& header, const void* data = nullptr,
                            std::size_t size = 0);
  /// Freezes the reported peak at the current VmHWM: what the body does afterwards (side
  /// measurements) is not charged to the peer.
  void mark_peak();
  [[nodiscard]] long long marked_peak() const { return marked_peak_; }
  /// (Re)starts the measurement: resets VmHWM and takes the current RSS as the baseline. It
  /// starts when the input has arrived; the body calls it again once it has decoded the input,
  /// so the decoded input counts in the baseline and not as the peer's.
  void start_measuring();
  [[nodiscard]] long long baseline_rss() const { return baseline_rss_; }
  [[nodiscard]] bool peak_reset() const { return peak_reset_; }

 private:
  int to_parent_, from_parent_;
  long long marked_peak_ = 0;
  bool peak_reset_ = false;
  long long baseline_rss_ = 0;
};

/// What came back from the child.
struct ChildOutcome {
  bool ok = false;             ///< the body returned normally and its result arrived
  std::string error;           ///< exception text, or how the child died
  std::vector<char> result;    ///< the body's return value
  long long baseline_rss_bytes = 0;  ///< VmRSS when the measurement started (input, program)
  long long peak_rss_bytes = 0;      ///< VmHWM at the end (after the reset at start)
  bool peak_reset = false;           ///< clear_refs worked; else the peak may include the input's
  /// Memory the peer itself needed: peak − baseline.
  [[nodiscard]] long long peer_peak_bytes() const { return peak_rss_bytes - baseline_rss_bytes; }
};

/// A request from the child: header and payload as one buffer (the payload starts at
/// `header_size`). Returns the reply.
using RequestHandler =
    std::function<std::vector<char>(const std::vector<char>& message, std::size_t header_size)>;

/// Where a process started by run_in_new_process finds its pipes.
inline constexpr int kPeerToParentFd = 3, kPeerFromParentFd = 4;

/// Starts `argv` (argv[0]: the executable's path) as a new process with its pipes on
/// kPeerToParentFd / kPeerFromParentFd, sends it `input`, answers its requests with `serve`
/// and returns its outcome. The program must hand control to run_as_new_process. Never throws
/// for failures of the child (they come back in ChildOutcome::error, e.g. when the program
/// cannot be started); throws std::runtime_error if fork or pipe fail.
ChildOutcome run_in_new_process(const std::vector<std::string>& argv, const std::vector<char>& input,
                                const RequestHandler& serve = {});

/// The started program's side: reads its input from the parent, runs `body` (which may move
/// from the input and should call channel.start_measuring() once it has decoded it), sends the
/// result or the exception's text. Returns the exit code for main (0: the result was sent).
int run_as_new_process(const std::function<std::vector<char>(std::vector<char>& input, ChildChannel&)>& body);

/// VmRSS and VmHWM of this process in bytes (0 when /proc is unavailable).
long long current_rss_bytes();
long long peak_rss_bytes();

}  // namespace arapedit::bench
