#pragma once
// Area-weighted vertex normals of a posed mesh, for smooth shading and visibility tests: each
// face's unnormalised normal (b − a) × (c − a), of length twice its area, summed at its three
// corners and normalised, so slivers do not tilt the shading. Sums and normals are floats in the
// vertex-buffer layout (x0 y0 z0 x1 …), written into buffers the caller owns: the interactive
// path (every solver frame) never touches the heap. The per-face and per-vertex passes are also
// exposed on ranges, for callers that split them between threads (each face range into its own
// sums). For a mesh's own per-corner normals (creases, flat faces) see mesh_normals.h.
// Thread-safety: reentrant; each function writes only its given output.
#include <span>

#include <Eigen/Core>

namespace arapedit {

/// Adds the area normals of faces [begin, end) of F to `sums` (3·#V floats; #V = V.rows()).
/// \throw InvalidInputError naming the face if one of its indices is outside [0, #V).
void add_face_area_normals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, Eigen::Index begin,
                           Eigen::Index end, float* sums);
/// The same from positions already packed as floats (3·#V; see pack_positions): there a
/// vertex's x, y, z share a cache line (about 2× faster on 173k vertices).
void add_face_area_normals(std::span<const float> positions, const Eigen::MatrixX3i& F, Eigen::Index begin,
                           Eigen::Index end, float* sums);

/// For vertices [begin, end): adds `more_sums` (another range's sums, or null) to `sums` and
/// makes each unit length. A vertex in no triangle, or only in degenerate ones, gets (0, 0, 0),
/// never NaN (the shader then falls back to the face normal).
void normalize_vertex_normals(float* sums, const float* more_sums, Eigen::Index begin, Eigen::Index end);

/// Both passes over the whole mesh: writes 3·#V floats into `normals` (size ≥ 3·#V).
/// \throw InvalidInputError if a face index is out of range.
void compute_vertex_normals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, std::span<float> normals);
/// The same from packed float positions (3·#V).
void compute_vertex_normals(std::span<const float> positions, const Eigen::MatrixX3i& F, std::span<float> normals);

/// Writes rows [begin, end) of V as floats x y z into `positions` (3·#V): the GL vertex layout.
void pack_positions(const Eigen::MatrixX3d& V, Eigen::Index begin, Eigen::Index end, float* positions);
/// All rows (size ≥ 3·#V).
void pack_positions(const Eigen::MatrixX3d& V, std::span<float> positions);

}  // namespace arapedit
