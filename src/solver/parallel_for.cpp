#include "solver/parallel_for.h"

#include <algorithm>
#include <string>
#include <system_error>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "geometry/errors.h"

namespace arapedit {

namespace {

// Spins until ready() or kSpin has passed; true if ready. Every 64 pauses it yields and reads
// the clock: when the thread it waits for has no core of its own (the editor's UI and llvmpipe,
// a factorization beside the live solver, more threads than cores), a spin that never yields
// held the core for the whole 200 µs each time (a review measured 20–640 µs a dispatch instead of
// 8–55 µs under load); with the yield, 7–14 µs, and ~3 µs idle.
template <class Ready>
bool spin_until(const Ready& ready) {
  const auto deadline = std::chrono::steady_clock::now() + ParallelFor::kSpin;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
#if defined(__x86_64__) || defined(__i386__)
      _mm_pause();
#endif
    }
    std::this_thread::yield();
    if (std::chrono::steady_clock::now() >= deadline) return ready();
  }
}

}  // namespace

ParallelFor::ParallelFor(int threads) {
  // The workers started are joined on any failure (a joinable thread's destructor would end
  // the process), and a thread that cannot start says what to change.
  try {
    workers_.reserve(static_cast<std::size_t>(std::max(1, threads) - 1));
    for (int i = 1; i < std::max(1, threads); ++i) workers_.emplace_back([this, i] { worker_loop(i); });
  } catch (const std::system_error& e) {
    const std::size_t started = workers_.size() + 1;  // the caller's thread counts
    stop_workers();
    throw SolverError("cannot start solver thread " + std::to_string(started + 1) + " of " +
                      std::to_string(threads) + " (" + e.what() +
                      "): use fewer threads, or raise this process's limits (ulimit -u for threads, -v for "
                      "their stacks' address space)");
  } catch (...) {
    stop_workers();
    throw;
  }
}

ParallelFor::~ParallelFor() { stop_workers(); }

void ParallelFor::stop_workers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_.store(true);
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
}

void ParallelFor::worker_loop(int index) {
  unsigned long long seen = 0;
  for (;;) {
    const auto dispatched = [&] { return generation_.load() != seen || stopping_.load(); };
    if (!spin_until(dispatched)) {
      std::unique_lock<std::mutex> lock(mutex_);
      sleeping_workers_.fetch_add(1);
      wake_.wait(lock, dispatched);
      sleeping_workers_.fetch_sub(1);
    }
    if (stopping_.load()) return;
    seen = generation_.load();  // acquire: body_ and n_ of this dispatch are visible
    const std::size_t chunks = workers_.size() + 1;
    const std::size_t begin = n_ * static_cast<std::size_t>(index) / chunks;
    const std::size_t end = n_ * static_cast<std::size_t>(index + 1) / chunks;
    try {
      if (begin < end) (*body_)(begin, end, index);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    if (pending_.fetch_sub(1) == 1 && caller_sleeping_.load()) {
      std::lock_guard<std::mutex> lock(mutex_);  // the caller is inside wait() or sees pending_ == 0
      done_.notify_one();
    }
  }
}

void ParallelFor::run(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& body) {
  if (workers_.empty() || n < 2 * (workers_.size() + 1)) {
    if (n > 0) body(0, n, 0);
    return;
  }
  dispatch(n, body);
}

void ParallelFor::run_rows(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& body) {
  if (n < kParallelRows) {
    if (n > 0) body(0, n, 0);
    return;
  }
  run(n, body);
}

void ParallelFor::run_beside(const std::function<void()>& here, const std::function<void()>& beside) {
  if (workers_.empty()) {
    here();
    beside();
    return;
  }
  // One index per thread: the caller takes index 0, the first worker index 1.
  dispatch(workers_.size() + 1, [&](std::size_t begin, std::size_t, int) {
    if (begin == 0) here();
    if (begin == 1) beside();
  });
}

void ParallelFor::dispatch(std::size_t n, const std::function<void(std::size_t, std::size_t, int)>& body) {
  // The previous dispatch has fully ended (pending_ reached 0), so no worker reads these now.
  body_ = &body;
  n_ = n;
  error_ = nullptr;
  pending_.store(static_cast<int>(workers_.size()));
  generation_.fetch_add(1);  // publishes body_ and n_
  if (sleeping_workers_.load() > 0) {
    std::lock_guard<std::mutex> lock(mutex_);  // a sleeper is inside wait() or sees the generation
    wake_.notify_all();
  }
  const std::size_t chunks = workers_.size() + 1;
  std::exception_ptr error;
  try {
    body(0, n / chunks, 0);
  } catch (...) {
    error = std::current_exception();
  }
  const auto all_done = [&] { return pending_.load() == 0; };
  if (!spin_until(all_done)) {
    std::unique_lock<std::mutex> lock(mutex_);
    caller_sleeping_.store(true);
    done_.wait(lock, all_done);
    caller_sleeping_.store(false);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error) error = error_;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace arapedit
