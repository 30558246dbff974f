#pragma once
// The vertex-painting brush: one footprint, two value kinds.
//
// Footprint (BrushFootprint): the vertices under a screen-space circle, each with a weight
// strength · profile(d / radius): 1 inside (1 − falloff)·radius, then a smoothstep down to 0 at
// the rim (falloff 0 = hard edge, 1 = smooth from the centre). Only vertices in front of the
// camera (and visible ones, when a visibility test is given) are under it.
//
// Value kinds — one dab moves each vertex under the footprint by its weight's fraction of the
// way toward a goal:
//  * painted rigidity k (StiffnessBrush): in log k, toward `high`, or `low` with Shift (so
//    0.1 → 1 → 10 are equal steps, and k stays > 0 as the solver requires);
//  * r-ring radius r (RingRadiusBrush): toward the brush's integer `value` (a plain stroke
//    only raises), or toward 1 with Shift. A stroke paints a real-valued working copy so
//    small dabs accumulate; the session stores it rounded (ring_radius_from_working).
// Shapes: V #V×3 (the displayed pose); stiffness / working r: #V values (empty = unpainted,
// resized to #V on the first dab).
// \throw InvalidInputError for a value vector of another non-zero size, or settings out of
// range (radius ≤ 0, falloff/strength outside [0, 1], stiffness limits not 0 < low < 1 < high,
// ring value outside [1, max_radius]).
// Thread-safety: reentrant free functions.
#include <vector>

#include <Eigen/Core>

#include "ui/picking.h"
#include "ui/screen_view.h"

namespace arapedit::ui {

/// Where a dab lands and how hard; shared by both value kinds.
struct BrushFootprint {
  double radius = 40.0;    ///< pixels
  double falloff = 0.6;    ///< [0, 1]
  double strength = 0.25;  ///< [0, 1], fraction of the remaining distance to the goal per dab
};

struct StiffnessBrush : BrushFootprint {
  double low = 0.1;   ///< the value Shift paints toward
  double high = 10.0; ///< the value a plain stroke paints toward
};

struct RingRadiusBrush : BrushFootprint {
  RingRadiusBrush() { strength = 0.35; }  // integer steps: a little firmer than the rigidity brush
  int value = 4;       ///< the r a plain stroke paints toward, in [1, max_radius]
  int max_radius = 8;  ///< top of the colour scale and of the value slider
};

/// Brush weight in [0, 1] at distance `d` pixels from the centre (0 outside the radius).
double brush_weight(const BrushFootprint& brush, double d);
inline double stiffness_brush_weight(const StiffnessBrush& brush, double d) { return brush_weight(brush, d); }

struct BrushHit {
  int vertex = 0;
  double weight = 0.0;  ///< (0, strength]
};

/// The vertices under one dab at `center` (pixels), with their weights, in vertex order.
/// \throw InvalidInputError for a footprint out of range.
std::vector<BrushHit> vertices_under_brush(const Eigen::MatrixX3d& V, const ScreenView& view,
                                           const Eigen::Vector2d& center, const BrushFootprint& brush,
                                           const VertexVisibility* visibility);

// ---- painted rigidity ----

/// One dab at `center` (pixels). Returns how many vertices changed.
int apply_stiffness_dab(std::vector<double>& stiffness, const Eigen::MatrixX3d& V, const ScreenView& view,
                        const Eigen::Vector2d& center, const StiffnessBrush& brush, bool lower,
                        const VertexVisibility* visibility);

/// The colour-map coordinate of k for display: log10(k) mapped from [log10 low, log10 high]
/// onto [0, 1], so k = 1 is the middle of a diverging map when the limits are reciprocal.
Eigen::VectorXd stiffness_display_values(const std::vector<double>& stiffness, int num_vertices,
                                         const StiffnessBrush& brush);

/// True when every value is 1 (the unpainted mesh: the session can store an empty vector).
bool stiffness_is_uniform(const std::vector<double>& stiffness);

// ---- r-ring radius ----

/// The stroke's working copy of a session's r: `vertex_r` as reals, or `default_r` everywhere
/// when it is empty. \throw InvalidInputError if vertex_r is neither empty nor #V long.
std::vector<double> ring_radius_working(const std::vector<int>& vertex_r, int default_r, int num_vertices);

/// One dab on the working copy (plain: raise toward brush.value; lower: toward 1). Returns how
/// many vertices changed their rounded r.
int apply_ring_radius_dab(std::vector<double>& working, const Eigen::MatrixX3d& V, const ScreenView& view,
                          const Eigen::Vector2d& center, const RingRadiusBrush& brush, bool lower,
                          const VertexVisibility* visibility);

/// The working copy rounded to integers ≥ 1, as SolverSettings::vertex_ring_radius; empty when
/// every r equals `default_r` (an unpainted session stores none).
std::vector<int> ring_radius_from_working(const std::vector<double>& working, int default_r);

/// Per-vertex r for display (`vertex_r`, or `default_r` where it is empty).
Eigen::VectorXd ring_radius_display_values(const std::vector<int>& vertex_r, int default_r, int num_vertices);

/// Vertices whose r differs from `default_r` (0 for an empty vector).
int ring_radius_painted_count(const std::vector<int>& vertex_r, int default_r);

}  // namespace arapedit::ui
