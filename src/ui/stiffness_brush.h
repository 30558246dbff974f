#pragma once
// The painted-rigidity brush: one dab raises (or, with Shift, lowers) the per-vertex stiffness
// k of the vertices under a screen-space circle, by a fraction of the way toward the brush's
// limit in log k (so 0.1 → 1 → 10 are equal steps, and k stays > 0 as the solver requires).
// Weight per vertex = strength · profile(d / radius): 1 inside (1 − falloff)·radius, then a
// smoothstep down to 0 at the rim (falloff 0 = hard edge, 1 = smooth from the centre).
// Shapes: V #V×3 (the displayed pose), stiffness #V values (empty = all 1; resized to #V).
// \throw InvalidInputError for a stiffness vector of another non-zero size, or settings out of
// range (radius ≤ 0, falloff/strength outside [0, 1], limits not 0 < low < 1 < high).
// Thread-safety: reentrant free functions.
#include <vector>

#include <Eigen/Core>

#include "ui/picking.h"
#include "ui/screen_view.h"

namespace arapedit::ui {

struct StiffnessBrush {
  double radius = 40.0;    ///< pixels
  double falloff = 0.6;    ///< [0, 1]
  double strength = 0.25;  ///< [0, 1], fraction of the remaining log-distance per dab
  double low = 0.1;        ///< the value Shift paints toward
  double high = 10.0;      ///< the value a plain stroke paints toward
};

/// Brush weight in [0, 1] at distance `d` pixels from the centre (0 outside the radius).
double stiffness_brush_weight(const StiffnessBrush& brush, double d);

/// One dab at `center` (pixels). Only vertices in front of the camera, and visible ones when
/// `visibility` is given, change. Returns how many vertices changed.
int apply_stiffness_dab(std::vector<double>& stiffness, const Eigen::MatrixX3d& V, const ScreenView& view,
                        const Eigen::Vector2d& center, const StiffnessBrush& brush, bool lower,
                        const VertexVisibility* visibility);

/// The colour-map coordinate of k for display: log10(k) mapped from [log10 low, log10 high]
/// onto [0, 1], so k = 1 is the middle of a diverging map when the limits are reciprocal.
Eigen::VectorXd stiffness_display_values(const std::vector<double>& stiffness, int num_vertices,
                                         const StiffnessBrush& brush);

/// True when every value is 1 (the unpainted mesh: the session can store an empty vector).
bool stiffness_is_uniform(const std::vector<double>& stiffness);

}  // namespace arapedit::ui
