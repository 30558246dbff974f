#include "solver/parallel_for.h"

#include <algorithm>

namespace arapedit {

ParallelFor::ParallelFor(int threads) {
  for (int i = 1; i < std::max(1, threads); ++i) workers_.emplace_back([this, i] { worker_loop(i); });
}

ParallelFor::~ParallelFor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void ParallelFor::worker_loop(int index) {
  unsigned long long seen = 0;
  for (;;) {
    const std::function<void(std::size_t, std::size_t, int)>* body;
    std::size_t n;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      body = body_;
      n = n_;
    }
    const std::size_t chunks = workers_.size() + 1;
    const std::size_t begin = n * static_cast<std::size_t>(index) / chunks;
    const std::size_t end = n * static_cast<std::size_t>(index + 1) / chunks;
    std::exception_ptr error;
    try {
      if (begin < end) (*body)(begin, end, index);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (error && !error_) error_ = error;
    if (--pending_ == 0) done_.notify_one();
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
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    n_ = n;
    pending_ = static_cast<int>(workers_.size());
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  const std::size_t chunks = workers_.size() + 1;
  std::exception_ptr error;
  try {
    body(0, n / chunks, 0);
  } catch (...) {
    error = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  if (!error) error = error_;
  if (error) std::rethrow_exception(error);
}

}  // namespace arapedit
