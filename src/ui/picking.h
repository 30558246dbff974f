#pragma once
// Picking on top of TriangleBvh: the surface point and the vertex under the cursor, and
// whether a vertex can be seen from the camera (for brush and box selection).
// Thread-safety: free functions and const members are reentrant; VertexVisibility borrows the
// BVH, which must outlive it and not be refitted while it is used.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ui/screen_view.h"
#include "ui/triangle_bvh.h"

namespace arapedit::ui {

/// The surface under a ray and the nearest corner of the hit triangle.
struct SurfacePick {
  int face = -1;
  int vertex = -1;  ///< the hit triangle's corner closest to `point`
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double t = 0.0;
};

/// Casts `ray`; nullopt when nothing (passing `filter`) is hit.
std::optional<SurfacePick> pick_surface(const TriangleBvh& bvh, const Ray& ray,
                                        FaceFilter filter);

/// "Can the camera see vertex v?": the vertex normal faces the camera and no triangle lies
/// between the camera and the vertex. Uses the BVH's current positions.
class VertexVisibility {
 public:
  /// `bvh` must stay alive and unchanged while this object is used.
  explicit VertexVisibility(const TriangleBvh& bvh);
  /// \throw InvalidInputError (from the constructor) if a face refers to a vertex outside V.
  [[nodiscard]] bool visible(int vertex, const ScreenView& view) const;

 private:
  const TriangleBvh* bvh_;
  std::vector<float> normals_;  ///< area-weighted unit vertex normals, x y z per vertex
  double epsilon_ = 0.0;  ///< distance tolerance for the vertex's own triangles, from the mesh size
};

}  // namespace arapedit::ui
