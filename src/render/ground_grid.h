#pragma once
// The ground grid's geometry, shared by the renderer (which draws it) and the editor (whose
// default snap step is its spacing, so a Ctrl-snapped drag moves by the lines the user sees).
// Thread-safety: pure functions.
#include <Eigen/Core>

#include "geometry/mesh.h"
#include "render/camera.h"

namespace arapedit {

/// Two unit axes spanning the ground plane under `up`.
void ground_plane_axes(UpAxis up, Eigen::Vector3d& u, Eigen::Vector3d& v);

/// The grid's line spacing under a mesh whose rest bounding box is `rest_bounds`: the power of
/// ten nearest a tenth of the mesh's extent on the ground (0.1 for a mesh 1 wide, 0.01 for one
/// 0.18 wide, 100 for one 900 wide).
double ground_grid_spacing(const BoundingBox& rest_bounds, UpAxis up);

}  // namespace arapedit
