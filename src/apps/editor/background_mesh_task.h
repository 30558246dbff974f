#pragma once
// BackgroundMeshTask<Value>: derives one value from an opened mesh on its own thread — the picking
// BVH (seconds on 5.5M triangles), the simplified triangle list drawn while dragging, and the
// r-ring radius estimate — so they build beside the GPU upload and the frames instead of
// stalling them.
//
// start() supersedes a running build (its result is dropped; the thread finishes on its own and
// is joined later or by the destructor). Inputs: an immutable mesh, shared.
// Errors: a failed build (bad indices, out of memory) is returned by take() as a message.
// Thread-safety: every member function on one (the UI) thread; `build` runs on the task's own.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "geometry/mesh.h"
#include "live/thread_priority.h"

namespace arapedit::editor {

template <class Value>
struct MeshTaskResult {
  std::shared_ptr<const Mesh> mesh;  ///< what it was built for
  Value value{};                     ///< default when `error` is set
  std::string error;
  double seconds = 0.0;  ///< the build's wall time
};

template <class Value>
class BackgroundMeshTask {
 public:
  /// `what` names the value in error messages ("the picking structure"); the thread runs
  /// `nice_increment` below the UI thread's priority.
  BackgroundMeshTask(std::string what, int nice_increment) : what_(std::move(what)), nice_(nice_increment) {}
  ~BackgroundMeshTask() {
    current_.reset();  // each ~Job joins its thread
    retired_.clear();
  }
  BackgroundMeshTask(const BackgroundMeshTask&) = delete;
  BackgroundMeshTask& operator=(const BackgroundMeshTask&) = delete;

  /// Runs build(*mesh) on a new thread.
  void start(std::shared_ptr<const Mesh> mesh, std::function<Value(const Mesh&)> build) {
    drop_finished_retired();
    if (current_) retired_.push_back(std::move(current_));
    auto job = std::make_shared<Job>();
    job->result.mesh = std::move(mesh);
    Job* raw = job.get();  // the owner outlives the thread: ~Job joins it
    job->thread = std::jthread([raw, build = std::move(build), what = what_, nice = nice_] {
      lower_this_thread_priority(nice);
      raw->run(build, what);
    });
    current_ = std::move(job);
  }
  /// A build for `mesh` runs (or waits to be taken). The mesh pointer is set before the thread starts.
  [[nodiscard]] bool building(const std::shared_ptr<const Mesh>& mesh) const {
    return current_ && current_->result.mesh == mesh;
  }
  [[nodiscard]] bool busy() const { return current_ != nullptr; }
  /// Seconds since the running build started (0 when idle).
  [[nodiscard]] double elapsed_seconds() const {
    if (!current_) return 0.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - current_->started).count();
  }
  /// The finished build, once; nullopt while it runs or when idle.
  std::optional<MeshTaskResult<Value>> take() {
    drop_finished_retired();
    if (!current_ || !current_->finished.load(std::memory_order_acquire)) return std::nullopt;
    MeshTaskResult<Value> out = std::move(current_->result);
    current_.reset();
    return out;
  }

 private:
  struct Job {
    std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
    MeshTaskResult<Value> result;  // written by the thread before `finished`, then read by take()
    std::atomic<bool> finished{false};
    std::jthread thread;  // last member: joined before the rest goes

    void run(const std::function<Value(const Mesh&)>& build, const std::string& what) {
      try {
        result.value = build(*result.mesh);
      } catch (const std::bad_alloc&) {
        result.error = "out of memory building " + what;
      } catch (const std::exception& e) {
        result.error = e.what();
      } catch (...) {
        result.error = "unknown error building " + what;
      }
      result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      finished.store(true, std::memory_order_release);
    }
  };

  void drop_finished_retired() {
    std::erase_if(retired_, [](const auto& job) { return job->finished.load(std::memory_order_acquire); });
  }

  std::string what_;
  int nice_ = 0;
  std::shared_ptr<Job> current_;
  std::vector<std::shared_ptr<Job>> retired_;
};

}  // namespace arapedit::editor
