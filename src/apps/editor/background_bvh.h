#pragma once
// BackgroundBvh: builds the picking BVH (ui::TriangleBvh over a mesh's rest positions) on its
// own thread. On 5.5M triangles the build takes seconds; started when an opened file is handed
// to the UI thread, it runs beside the GPU upload and the first frame instead of before them.
// Until it is ready, picking finds nothing (the viewport shows a note).
//
// start() supersedes a running build (its result is dropped; the thread finishes on its own and
// is joined later or by the destructor). Inputs: an immutable mesh (V #V×3, F #F×3), shared.
// Errors: a failed build (bad indices, out of memory) is returned by take() as a message.
// Thread-safety: every member function on one (the UI) thread; the build runs on its own.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/mesh.h"
#include "ui/triangle_bvh.h"

namespace arapedit::editor {

struct BuiltBvh {
  std::shared_ptr<const Mesh> mesh;  ///< what it was built for
  ui::TriangleBvh bvh;               ///< empty when `error` is set
  std::string error;
  double seconds = 0.0;  ///< the build's wall time
};

class BackgroundBvh {
 public:
  BackgroundBvh() = default;
  ~BackgroundBvh();
  BackgroundBvh(const BackgroundBvh&) = delete;
  BackgroundBvh& operator=(const BackgroundBvh&) = delete;

  void start(std::shared_ptr<const Mesh> mesh);
  /// A build for `mesh` runs (or waits to be taken).
  [[nodiscard]] bool building(const std::shared_ptr<const Mesh>& mesh) const;
  [[nodiscard]] bool busy() const { return current_ != nullptr; }
  /// Seconds since the running build started (0 when idle).
  [[nodiscard]] double elapsed_seconds() const;
  /// The finished build, once; nullopt while it runs or when idle.
  std::optional<BuiltBvh> take();

 private:
  struct Job;
  std::shared_ptr<Job> current_;
  std::vector<std::shared_ptr<Job>> retired_;
};

}  // namespace arapedit::editor
