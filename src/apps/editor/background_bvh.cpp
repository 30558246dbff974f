#include "apps/editor/background_bvh.h"

#include <atomic>
#include <chrono>
#include <new>
#include <thread>
#include <utility>

#include "live/thread_priority.h"

namespace arapedit::editor {

struct BackgroundBvh::Job {
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  BuiltBvh result;                   // written by the thread before `finished`, then read here
  std::atomic<bool> finished{false};
  std::jthread thread;               // last member: joined before the rest goes

  void run() {
    lower_this_thread_priority(3);  // the UI thread's frames first (see BackgroundOpen)
    try {
      result.bvh = ui::TriangleBvh(result.mesh->V, result.mesh->F);
    } catch (const std::bad_alloc&) {
      result.error = "out of memory building the picking structure";
    } catch (const std::exception& e) {
      result.error = e.what();
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    finished.store(true, std::memory_order_release);
  }
};

BackgroundBvh::~BackgroundBvh() {
  current_.reset();  // each ~Job joins its thread
  retired_.clear();
}

void BackgroundBvh::start(std::shared_ptr<const Mesh> mesh) {
  std::erase_if(retired_, [](const auto& job) { return job->finished.load(std::memory_order_acquire); });
  if (current_) retired_.push_back(std::move(current_));
  auto job = std::make_shared<Job>();
  job->result.mesh = std::move(mesh);
  Job* raw = job.get();  // the owner outlives the thread: ~Job joins it
  job->thread = std::jthread([raw] { raw->run(); });
  current_ = std::move(job);
}

bool BackgroundBvh::building(const std::shared_ptr<const Mesh>& mesh) const {
  return current_ && current_->result.mesh == mesh;  // the mesh pointer is set before the thread starts
}

double BackgroundBvh::elapsed_seconds() const {
  if (!current_) return 0.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - current_->started).count();
}

std::optional<BuiltBvh> BackgroundBvh::take() {
  std::erase_if(retired_, [](const auto& job) { return job->finished.load(std::memory_order_acquire); });
  if (!current_ || !current_->finished.load(std::memory_order_acquire)) return std::nullopt;
  BuiltBvh out = std::move(current_->result);
  current_.reset();
  return out;
}

}  // namespace arapedit::editor
