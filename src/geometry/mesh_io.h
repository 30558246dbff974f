#pragma once
// Reading and writing meshes: OBJ (tinyobjloader; polygons triangulated as fans, UVs and
// normals kept), OFF/COFF/NOFF/STOFF (comments, non-zero edge counts), PLY (ASCII and binary
// little/big-endian). The format is chosen from the file extension (case-insensitive).
//
// Reading policy, the same for every format:
//  - vertex order is the file's, exactly: no merging, no reordering, unreferenced vertices kept;
//  - polygons are fan-triangulated from their first corner (v0, vi, vi+1), in file order;
//  - triangles with a repeated vertex index are dropped (with a warning): they have no area
//    and give the solver zero-length edges. A file whose faces are all degenerate is an error;
//  - coordinates are parsed correctly rounded, so write -> read reproduces V bit for bit
//    (writers print the shortest decimal form that reads back exactly);
//  - declared counts are checked against the bytes left in the file before anything is
//    reserved, so a lying header (10^9 vertices, 3 present) fails fast in O(file size) memory;
//  - colours: COFF integers are 0..255 and floats 0..1 (Geomview's rule; floats above 1 read as
//    0..255 too); PLY integer types /255.
// Thread-safety: all functions are reentrant; they share no state.
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/mesh.h"

namespace arapedit {

/// Non-fatal findings of a read, in plain words for the user: "triangulated 2398 polygons
/// with more than 3 vertices", "dropped 3 degenerate triangles with a repeated vertex index",
/// "2 unreferenced vertices", "texture coordinates dropped: only 10 of 20 faces have them",
/// ignored unknown OBJ keywords, trailing data after the last element.
struct MeshReadReport {
  std::vector<std::string> warnings;
};

/// Reads a mesh. Vertex order is preserved exactly (no merging, no reordering).
/// \throw IOError if the file cannot be opened: "<path>: no such file", "<path>: is a directory".
/// \throw InvalidInputError naming file and line ("<path>:<line>: <what>"; binary PLY gives
///        the element and its byte offset instead) for malformed content: unknown extension
///        (the message lists the supported ones), truncated data, non-numeric tokens, NaN/Inf
///        coordinates, out-of-range face indices, faces with fewer than 3 vertices, no
///        vertices or no faces, binary garbage in a text format.
Mesh read_mesh(const std::filesystem::path& path, MeshReadReport* report = nullptr);

/// Reads a mesh from bytes already in memory, with read_mesh's rules and messages: `name`
/// picks the format by its extension and names the data in messages. Nothing is opened, so
/// tools and fuzzers can feed arbitrary bytes. \throw InvalidInputError as read_mesh.
Mesh read_mesh_from_buffer(std::string data, const std::filesystem::path& name,
                           MeshReadReport* report = nullptr);

/// Writes a mesh atomically (temporary file in the same folder, fsync, rename).
/// OBJ keeps UVs, normals and vertex colours when present; OFF writes COFF (0..255 integers)
/// when vertex colours are present; PLY is binary little-endian with double coordinates.
/// \throw InvalidInputError for an unknown extension, or a mesh validate_mesh rejects (empty,
///        non-finite, indices out of range) — nothing is written then;
///        IOError when the write fails (the previous file, if any, is left intact).
void write_mesh(const std::filesystem::path& path, const Mesh& mesh);

/// What of `mesh` the format `path` names cannot keep, for a warning before or after the
/// write: e.g. "texture coordinates (the OFF writer keeps none)", "per-corner normals (PLY
/// keeps one per vertex)". Empty when everything is kept (always for OBJ). \throw InvalidInputError for an
/// unknown extension.
std::vector<std::string> what_write_mesh_drops(const std::filesystem::path& path, const Mesh& mesh);

/// Supported extensions, lower-case with the dot: ".obj", ".off", ".ply".
const std::vector<std::string>& supported_mesh_extensions();

/// What write_mesh would refuse before writing a byte, checked up front so that a command can
/// say so before it spends a solve: an unknown extension, an existing directory, a missing
/// or unwritable folder. \throw InvalidInputError or IOError with write_mesh's messages.
void check_mesh_output_path(const std::filesystem::path& path);

}  // namespace arapedit
