#pragma once
// Normals for a posed mesh: the file's normals describe the rest shape, so a deformed copy
// written with them shades wrongly in every other tool.
// Thread-safety: reentrant (changes only the mesh passed in).
#include "geometry/mesh.h"

namespace arapedit {

/// Recomputes the normals for mesh.V, keeping the file's shading structure: a face whose three
/// corners share one normal (flat shading) gets its own face normal; every other corner gets the
/// area-weighted normal of the faces around its vertex that use the same file normal there, so a
/// smooth vertex stays smooth and normals split at a crease stay split. N and F_normal are
/// rewritten (an index shared by faces far apart is no longer shared). Triangles without area
/// keep the file's normal. Does nothing when the mesh has no per-corner normals.
void recompute_normals(Mesh& mesh);

}  // namespace arapedit
