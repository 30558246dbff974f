#pragma once
// Selection: the set of selected vertices (one flag per vertex), and the screen-space region
// queries that feed it — brush (a circle under the cursor) and box (a dragged rectangle),
// optionally restricted to the vertices the camera can see.
// Thread-safety: a Selection is a value type (not synchronised); the query functions are
// reentrant.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ui/picking.h"
#include "ui/screen_view.h"

namespace arapedit::ui {

/// How a set of vertices combines with the current selection (Shift adds, Ctrl removes).
enum class SelectionOp { replace, add, remove };

class Selection {
 public:
  Selection() = default;
  explicit Selection(int num_vertices) : flags_(static_cast<std::size_t>(num_vertices), 0) {}

  [[nodiscard]] int size() const { return static_cast<int>(flags_.size()); }  ///< #V
  [[nodiscard]] int count() const { return count_; }  ///< number selected
  [[nodiscard]] bool empty() const { return count_ == 0; }
  /// \throw InvalidInputError for an index outside [0, size()).
  [[nodiscard]] bool contains(int vertex) const;
  /// Selected indices, ascending.
  [[nodiscard]] std::vector<int> indices() const;

  /// Combines `vertices` with the selection. \throw InvalidInputError for an index out of range.
  void apply(SelectionOp op, const std::vector<int>& vertices);
  void select_all();
  void clear();
  void invert();

  bool operator==(const Selection& other) const { return flags_ == other.flags_; }
  [[nodiscard]] const std::vector<std::uint8_t>& flags() const { return flags_; }

 private:
  void check(int vertex) const;
  std::vector<std::uint8_t> flags_;
  int count_ = 0;
};

/// Vertices of V projecting into the circle (center, radius in pixels) and in front of the
/// camera. With `visibility`, only the vertices it reports visible are kept; without, the
/// query selects through the mesh. Ascending order.
std::vector<int> vertices_in_circle(const Eigen::MatrixX3d& V, const ScreenView& view,
                                    const Eigen::Vector2d& center, double radius,
                                    const VertexVisibility* visibility);

/// Vertices projecting within `radius` pixels of the segment from `from` to `to`: the brush
/// swept along the mouse's path since the last frame, so a fast stroke on a slow frame (a big
/// mesh) leaves no gaps between its circles. `from == to` is vertices_in_circle.
std::vector<int> vertices_in_stroke(const Eigen::MatrixX3d& V, const ScreenView& view, const Eigen::Vector2d& from,
                                    const Eigen::Vector2d& to, double radius, const VertexVisibility* visibility);

/// Vertices projecting into the axis-aligned rectangle spanned by corners a and b (any order).
std::vector<int> vertices_in_box(const Eigen::MatrixX3d& V, const ScreenView& view,
                                 const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 const VertexVisibility* visibility);

}  // namespace arapedit::ui
