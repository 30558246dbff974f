#pragma once
// LatestWinsWorker<Job, Result>: one helper thread that runs the newest submitted job, for work
// too slow for the thread that asks for it (a factorization, a distortion evaluation) whose
// requests can arrive faster than they finish.
//
// Latest wins: submit() replaces a queued job that has not started. A running job cannot be
// interrupted and runs to its end; what happens to its result then is the owner's choice:
// - Superseded::discard: dropped when a newer job was submitted meanwhile (a factorization for
//   an old handle set is wrong, not just late), and a finished result not yet taken is dropped
//   by the next submit() too. A result dropped as it finishes is destroyed on the helper, so
//   freeing a large one (a factor) does not stall the caller; one dropped by submit() goes
//   with that call.
// - Superseded::deliver: kept until a newer one replaces it (a slightly old distortion map is
//   worth showing while the new one is computed; the caller tells them apart by its own tags).
// At most one job runs at a time, so memory and CPU stay bounded however fast jobs arrive.
//
// `run` is called on the helper thread and must not throw: it reports failures in its Result.
// State that only `run` touches may live in the owner, provided the worker is declared after it
// (the worker's destructor joins the helper before that state goes).
// Thread-safety: every member function may be called from any thread; `run` and `on_result`
// run on the helper (on_result after each result is ready for take(), so it may wake a poller).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>
#include <utility>

#include "live/thread_priority.h"

namespace arapedit {

enum class Superseded { discard, deliver };

template <class Job, class Result>
class LatestWinsWorker {
 public:
  struct Options {
    Superseded superseded = Superseded::discard;
    std::function<void()> on_result;  ///< optional, on the helper
    int thread_nice = 0;              ///< the helper runs this much below the creator's priority
  };

  LatestWinsWorker(std::function<Result(Job&)> run, Options options)
      : run_(std::move(run)), options_(std::move(options)), thread_([this](std::stop_token stop) { loop(stop); }) {}
  ~LatestWinsWorker() { request_stop(); }  // the jthread joins: at most one job in flight
  LatestWinsWorker(const LatestWinsWorker&) = delete;
  LatestWinsWorker& operator=(const LatestWinsWorker&) = delete;

  /// Queues `job`, replacing a queued one (see Superseded for a running one's result). After
  /// request_stop() it is dropped: no job runs any more.
  void submit(Job job) {
    std::optional<Result> stale;  // destroyed outside the lock
    {
      std::lock_guard lock(mutex_);
      if (thread_.get_stop_token().stop_requested()) return;
      ++submitted_;
      queued_ = std::move(job);
      if (options_.superseded == Superseded::discard) stale = std::exchange(result_, std::nullopt);
    }
    wake_.notify_one();
  }
  /// The newest finished result, once; nullopt when there is none new.
  std::optional<Result> take() {
    std::lock_guard lock(mutex_);
    return std::exchange(result_, std::nullopt);
  }
  /// A job is queued or running (running includes freeing a dropped result and on_result).
  [[nodiscard]] bool busy() const {
    std::lock_guard lock(mutex_);
    return queued_.has_value() || running_;
  }
  /// Blocks until no job is queued or running, or `timeout`; false on timeout. Not from `run`
  /// or `on_result` (the helper is running then: it would wait for the timeout).
  bool wait_idle(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return idle_.wait_for(lock, timeout, [&] { return !queued_ && !running_; });
  }
  /// Drops a queued job that has not started (a running one goes on); later submits run as usual.
  void drop_queued() {
    std::lock_guard lock(mutex_);
    queued_.reset();
    idle_.notify_all();
  }
  /// No further job starts (a queued one is dropped); a running one finishes and its result is
  /// dropped.
  void request_stop() {
    thread_.request_stop();
    {
      std::lock_guard lock(mutex_);
      queued_.reset();
    }
    wake_.notify_all();
    idle_.notify_all();
  }

 private:
  void loop(std::stop_token stop) {
    lower_this_thread_priority(options_.thread_nice);
    for (;;) {
      std::optional<Job> job;
      std::uint64_t ticket = 0;
      {
        std::unique_lock lock(mutex_);
        // wait() returns the predicate's value even when woken by the stop, so a queued job
        // would still start: the stop is checked on its own.
        wake_.wait(lock, stop, [&] { return queued_.has_value(); });
        if (stop.stop_requested()) return;
        job = std::exchange(queued_, std::nullopt);
        ticket = submitted_;
        running_ = true;
      }
      std::optional<Result> result = run_(*job);
      job.reset();  // release what the job holds (a mesh) before publishing
      bool published = false;
      {
        std::lock_guard lock(mutex_);
        const bool current = options_.superseded == Superseded::deliver || ticket == submitted_;
        if (!stop.stop_requested() && current) {
          result_ = std::move(result);
          published = true;
        }
      }
      result.reset();  // a dropped result is freed here, on the helper
      if (published && options_.on_result) options_.on_result();
      {
        std::lock_guard lock(mutex_);
        running_ = false;  // only now: once idle, the callback has run and nothing is left to free
      }
      idle_.notify_all();
    }
  }

  std::function<Result(Job&)> run_;
  Options options_;
  mutable std::mutex mutex_;
  std::condition_variable_any wake_;
  std::condition_variable idle_;
  std::optional<Job> queued_;
  std::optional<Result> result_;
  std::uint64_t submitted_ = 0;  ///< jobs submitted so far: a running job's ticket is current if it equals this
  bool running_ = false;
  std::jthread thread_;  // last: started after, and joined before, the state above
};

}  // namespace arapedit
