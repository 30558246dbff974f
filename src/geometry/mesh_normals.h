#pragma once
// Normals for a posed mesh: the file's normals describe the rest shape, so a deformed copy
// written with them shades wrongly in every other tool.
// Thread-safety: reentrant (changes only the mesh passed in).
#include "geometry/mesh.h"

namespace arapedit {

/// Recomputes mesh.N for mesh.V, keeping the file's shading structure: normal n becomes the
/// area-weighted sum of the face normals of the triangles whose corners use n (F_normal), so a
/// per-face normal stays its face's, a normal shared around a vertex becomes a smooth vertex
/// normal and normals split at a crease stay split. A normal no corner uses, or one whose
/// triangles have no area, keeps its old value. Does nothing when the mesh has no normals.
void recompute_normals(Mesh& mesh);

}  // namespace arapedit
