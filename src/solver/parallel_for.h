#pragma once
// A tiny fork-join pool for the solver's data-parallel loops (local step, right-hand side).
// Threads are created once and joined in the destructor; run() splits [0, n) into one
// contiguous chunk per thread, the calling thread taking the first.
//
// An iteration dispatches about a dozen short passes. Waking a sleeping thread through a
// condition variable took ~30 µs on this project's 2-core VM, so after each pass the threads
// spin for a short while (kSpin) on the next dispatch (workers) or the last chunk (caller)
// before they sleep: back-to-back passes then start in about a microsecond, and an idle pool
// still sleeps.
// Thread-safety: run() and run_beside() must be called from one thread at a time (the solver's).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace arapedit {

class ParallelFor {
 public:
  /// `threads` ≥ 1 in total, counting the caller.
  explicit ParallelFor(int threads);
  ~ParallelFor();
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  /// Calls body(begin, end, chunk_index) on disjoint chunks covering [0, n); returns when all
  /// are done. Exceptions from a chunk are rethrown here.
  void run(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& body);

  /// Below this many items a pass over rows stays on the calling thread: waking the others
  /// costs more than they save.
  static constexpr std::size_t kParallelRows = 32768;

  /// run() for a pass over n rows when n ≥ kParallelRows; below, body(0, n, 0) here.
  void run_rows(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& body);

  /// Runs `here` on the calling thread while a worker runs `beside` (with one thread: one after
  /// the other); returns when both are done. An exception from either is rethrown here.
  void run_beside(const std::function<void()>& here, const std::function<void()>& beside);

  [[nodiscard]] int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// How long a thread spins for the next dispatch or the last chunk before it sleeps: well
  /// above the gaps between an iteration's passes, short enough that a pool between solves
  /// costs no CPU.
  static constexpr std::chrono::microseconds kSpin{200};

 private:
  void worker_loop(int index);
  void stop_workers();  // joins every worker started
  void dispatch(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& body);

  std::vector<std::thread> workers_;
  // The dispatch, published by generation_'s increment (release) and read after it (acquire).
  const std::function<void(std::size_t, std::size_t, int)>* body_ = nullptr;
  std::size_t n_ = 0;
  std::atomic<unsigned long long> generation_{0};
  std::atomic<int> pending_{0};  // workers not yet done with the current dispatch
  // Sleeping: a thread announces itself (under mutex_) before it waits, and the other side
  // notifies only when someone announced; seq_cst on both sides rules out a lost wakeup.
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::atomic<int> sleeping_workers_{0};
  std::atomic<bool> caller_sleeping_{false};
  std::atomic<bool> stopping_{false};
  std::exception_ptr error_;  // set under mutex_ by a failing chunk; reset by dispatch() between dispatches
};

}  // namespace arapedit
