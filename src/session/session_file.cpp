// The session JSON file. Layout (format 1.2), keys always in this order:
//
//   {
//     "format": "arapedit-session",
//     "version": "1.0",
//     "mesh": {"path": "bar.obj", "vertex_count": 2, "face_count": 1, "hash": "<16 hex digits>"},
//     "solver": {"energy": "spokes", "weights": "clamped", "max_iterations": 200, "tolerance": 0.0001,
//                "anderson_history": 0, "sr_alpha": 0.02, "ring_radius": 2, "material_lambda": 10.0,
//                ["vertex_stiffness": [...], "vertex_ring_radius": [...]]},
//     "groups": [{"name": ..., "role": "anchor"|"movable", "translation": [x, y, z],
//                 "rotation": {"w": .., "x": .., "y": .., "z": ..}, "pivot": [x, y, z],
//                 "color": [r, g, b], "visible": true, "vertices": [i, j, ...]}, ...],
//     ["pose": {"path": "arm.pose", "hash": "<16 hex digits>",
//               ["converged": {"session_hash": "<16 hex digits>", ["energy": ..]}]}],
//     ["camera": {"target": [x, y, z], "yaw_degrees": .., "pitch_degrees": .., "distance": ..,
//                 "fov_degrees": .., ["up": "z"]}]
//   }
//
// Format 1.1 adds "pose" (the pose file saved beside the session, session_pose.h) and the
// camera's "up" ("y" by default, or "z" for meshes modelled Z-up). A file is written as the
// lowest version that holds what it stores: 1.0 without a pose and a Z-up camera, so earlier
// builds read those sessions without a warning. Format 1.2 adds the pose's "converged": the
// pose was the solve's converged answer, for the session whose text (written without its pose
// and camera) has that FNV-1a hash.
// Written by hand rather than by json::dump so that short vectors stay on one line and long
// index lists wrap at a fixed width (small diffs when a group changes). Numbers are formatted by
// nlohmann's shortest round-trip double printer, so save → load → save is byte-identical.
// Required on load: format, version, mesh.*, groups and each group's name, role, translation,
// rotation, pivot, vertices. Optional (defaults): solver and each of its keys, color, visible,
// camera.
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/number_parsing.h"
#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/utf8_decode.h"
#include "geometry/file_reading.h"
#include "geometry/file_names.h"
#include "geometry/mesh_io.h"
#include "geometry/text_blanks.h"
#include "session/fnv1a_hash.h"
#include "session/session.h"
#include "session/session_pose.h"

namespace arapedit {
namespace {

using nlohmann::json;

constexpr const char* kFormatName = "arapedit-session";
constexpr int kMajor = 1;
constexpr int kMinor = 3;
constexpr int kMaxDepth = 32;  // the format nests 4 deep; deeper input is hostile, stop early

// ---- Writing ---------------------------------------------------------------------------------

std::string number(double v) { return json(v).dump(); }
std::string quoted(const std::string& s) {
  try {
    return json(s).dump();
  } catch (const json::exception&) {
    throw InvalidInputError("session: text '" + s + "' is not valid UTF-8 and cannot be saved");
  }
}
std::string vec3(const Eigen::Vector3d& v) {
  // Appends rather than chains operator+: GCC 12 reports a false -Wrestrict on `"[" + string`.
  std::string out = "[";
  out.append(number(v.x())).append(", ").append(number(v.y())).append(", ").append(number(v.z())).append("]");
  return out;
}

// A JSON array of scalars, `per_line` items per line, indented under `indent`.
template <typename T>
std::string wrapped_array(const std::vector<T>& items, int per_line, const std::string& indent) {
  if (items.empty()) return "[]";
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i % static_cast<std::size_t>(per_line) == 0) out += "\n" + indent + "  ";
    else out += " ";
    if constexpr (std::is_same_v<T, double>) out += number(items[i]);
    else out += std::to_string(items[i]);
    if (i + 1 < items.size()) out += ",";
  }
  out += "\n" + indent + "]";
  return out;
}

std::filesystem::path path_for_file(const std::filesystem::path& mesh, const std::filesystem::path& session_dir) {
  const auto mesh_abs = std::filesystem::absolute(mesh).lexically_normal();
  const auto dir_abs = std::filesystem::absolute(session_dir.empty() ? "." : session_dir).lexically_normal();
  auto rel = mesh_abs.lexically_relative(dir_abs);
  return rel.empty() ? mesh_abs : rel;
}

// ---- Reading ---------------------------------------------------------------------------------

std::string type_of(const json& j) {
  if (j.is_null()) return "null (NaN or Infinity are written as null by some JSON writers)";
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_number_integer() || j.is_number_unsigned()) return "the integer " + j.dump();
  if (j.is_number_float()) return "the number " + j.dump();
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}

struct Reader {
  const std::string& source;
  std::vector<std::string>* warnings;
  int file_minor = kMinor;
  std::vector<std::string>* unread = nullptr;  // the unknown fields' names, when collected

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InvalidInputError(source + ": " + field + ": " + problem);
  }
  void warn(const std::string& text) const {
    if (warnings) warnings->push_back(source + ": " + text);
  }

  void expect_object(const json& j, const std::string& field) const {
    if (!j.is_object()) fail(field, "expected an object, got " + type_of(j));
  }
  const json* find(const json& object, const char* key) const {
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  const json& require(const json& object, const char* key, const std::string& field) const {
    const json* j = find(object, key);
    if (!j) fail(field.empty() ? std::string(key) : field + "." + key, "missing (required field)");
    return *j;
  }
  // Unknown keys are ignored with a warning: expected from a newer minor version, a likely
  // typo otherwise (the warning says which).
  void warn_unknown(const json& object, const std::string& field, std::initializer_list<const char*> known) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      const bool is_known = std::any_of(known.begin(), known.end(), [&](const char* k) { return it.key() == k; });
      if (is_known) continue;
      const std::string name = field.empty() ? it.key() : field + "." + it.key();
      if (unread) unread->push_back(name);
      if (file_minor > kMinor)
        warn("ignored unknown field '" + name + "' (the file is format " + std::to_string(kMajor) + "." +
             std::to_string(file_minor) + ", this build reads " + std::to_string(kMajor) + "." +
             std::to_string(kMinor) + ")");
      else
        warn("ignored unknown field '" + name + "' (misspelt?)");
    }
  }

  double number(const json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "expected a number, got " + type_of(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(field, "is not finite");
    return v;
  }
  // Worded as validate_session words its ranges, so a value reads the same whichever finds it.
  [[noreturn]] void out_of_range(const std::string& field, const json& j, long long lo, long long hi) const {
    fail(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j.dump());
  }
  long long integer(const json& j, const std::string& field, long long lo, long long hi) const {
    if (j.is_number_float()) {
      // Digits past 64 bits reach here as a double: a whole number, only out of range.
      const double v = j.get<double>();
      if (std::isfinite(v) && v == std::floor(v) && std::abs(v) >= 9.2e18) out_of_range(field, j, lo, hi);
      fail(field, "expected an integer, got " + type_of(j));
    }
    if (j.is_number_unsigned()) {
      const auto u = j.get<std::uint64_t>();
      if ((lo > 0 && u < static_cast<std::uint64_t>(lo)) || u > static_cast<std::uint64_t>(hi)) out_of_range(field, j, lo, hi);
      return static_cast<long long>(u);
    }
    if (!j.is_number_integer()) fail(field, "expected an integer, got " + type_of(j));
    const auto v = j.get<long long>();
    if (v < lo || v > hi) out_of_range(field, j, lo, hi);
    return v;
  }
  int int_value(const json& j, const std::string& field, int lo = std::numeric_limits<int>::min(),
                int hi = std::numeric_limits<int>::max()) const {
    return static_cast<int>(integer(j, field, lo, hi));
  }
  std::uint64_t hash64(const json& j, const std::string& field) const {
    const std::string hash = string(j, field);
    if (hash.size() != 16 || !std::all_of(hash.begin(), hash.end(), [](char c) {
          return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
        }))
      fail(field, "'" + hash + "' is not 16 lower-case hexadecimal digits");
    return std::stoull(hash, nullptr, 16);
  }
  std::string string(const json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, "expected a string, got " + type_of(j));
    return j.get<std::string>();
  }
  bool boolean(const json& j, const std::string& field) const {
    if (!j.is_boolean()) fail(field, "expected true or false, got " + type_of(j));
    return j.get<bool>();
  }
  const json& array(const json& j, const std::string& field) const {
    if (!j.is_array()) fail(field, "expected an array, got " + type_of(j));
    return j;
  }
  Eigen::Vector3d vec3(const json& j, const std::string& field) const {
    if (!j.is_array() || j.size() != 3) fail(field, "expected an array of 3 numbers, got " + (j.is_array() ? "an array of " + std::to_string(j.size()) : type_of(j)));
    Eigen::Vector3d v;
    for (int c = 0; c < 3; ++c) v[c] = number(j[static_cast<std::size_t>(c)], field + "[" + std::to_string(c) + "]");
    return v;
  }
  // Calls a settings parser (which throws InvalidInputError without a field) with a field path.
  template <typename F>
  auto named(const std::string& field, F&& f) const {
    try {
      return f();
    } catch (const InvalidInputError& e) {
      fail(field, e.what());
    }
  }
};

void parse_version(const Reader& r, const json& root, int& major, int& minor) {
  const std::string text = r.string(r.require(root, "version", ""), "version");
  const auto dot = text.find('.');
  auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 6 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (dot == std::string::npos || !digits(text.substr(0, dot)) || !digits(text.substr(dot + 1)))
    r.fail("version", "'" + text + "' is not of the form MAJOR.MINOR (e.g. \"1.0\"; each part at most 6 digits)");
  major = std::stoi(text.substr(0, dot));
  minor = std::stoi(text.substr(dot + 1));
  if (major != kMajor)
    r.fail("version", "format version " + text + " is not supported: this build reads version " +
                          std::to_string(kMajor) + ".x (a file from a " +
                          (major > kMajor ? "newer arapedit; update arapedit" : "older, unsupported format") + ")");
}

// A path in the file: relative to the session's folder (or absolute), never empty or with NUL.
std::filesystem::path file_path(const Reader& r, const json& j, const std::string& field,
                                const std::filesystem::path& session_dir) {
  const std::string path = r.string(j, field);
  if (path.empty()) r.fail(field, "is empty");
  if (path.find('\0') != std::string::npos) r.fail(field, "contains a NUL character");
  const std::filesystem::path p = std::filesystem::path(path);
  return (p.is_absolute() ? p : session_dir / p).lexically_normal();
}

void parse_mesh(const Reader& r, const json& root, const std::filesystem::path& session_dir, Session& s) {
  const json& m = r.require(root, "mesh", "");
  r.expect_object(m, "mesh");
  r.warn_unknown(m, "mesh", {"path", "vertex_count", "face_count", "hash"});
  s.mesh_path = file_path(r, r.require(m, "path", "mesh"), "mesh.path", session_dir);
  s.fingerprint.vertex_count = r.int_value(r.require(m, "vertex_count", "mesh"), "mesh.vertex_count", 0);
  s.fingerprint.face_count = r.int_value(r.require(m, "face_count", "mesh"), "mesh.face_count", 0);
  s.fingerprint.hash = r.hash64(r.require(m, "hash", "mesh"), "mesh.hash");
}

void parse_pose_reference(const Reader& r, const json& root, const std::filesystem::path& session_dir, Session& s) {
  const json* pj = r.find(root, "pose");
  if (!pj || pj->is_null()) return;
  r.expect_object(*pj, "pose");
  r.warn_unknown(*pj, "pose", {"path", "hash", "converged"});
  SessionPose pose;
  pose.path = file_path(r, r.require(*pj, "path", "pose"), "pose.path", session_dir);
  pose.hash = r.hash64(r.require(*pj, "hash", "pose"), "pose.hash");
  s.pose = pose;
}

// The hash "converged" names, read; compared with the session's own once the whole file is read.
// A damaged claim is dropped with a warning, not the session: the pose stays a start, as a bad
// pose file costs only a solve.
std::optional<std::uint64_t> parse_pose_convergence(const Reader& r, const json& root, Session& s) {
  const json* pj = r.find(root, "pose");
  if (!pj || pj->is_null() || !s.pose) return std::nullopt;
  const json* cj = r.find(*pj, "converged");
  if (!cj || cj->is_null()) return std::nullopt;
  try {
    r.expect_object(*cj, "pose.converged");
    r.warn_unknown(*cj, "pose.converged", {"session_hash", "energy"});
    const std::uint64_t hash =
        r.hash64(r.require(*cj, "session_hash", "pose.converged"), "pose.converged.session_hash");
    double energy = std::numeric_limits<double>::quiet_NaN();
    if (const json* e = r.find(*cj, "energy")) {
      energy = r.number(*e, "pose.converged.energy");
      if (energy < 0.0) r.fail("pose.converged.energy", "must be >= 0, got " + e->dump());
    }
    s.pose->energy = energy;
    return hash;
  } catch (const InvalidInputError& e) {
    if (r.warnings) r.warnings->push_back(std::string(e.what()) + "; the claim is ignored (the pose is only where the solve starts)");
    return std::nullopt;
  }
}

void parse_solver(const Reader& r, const json& root, Session& s) {
  const json* sj = r.find(root, "solver");
  if (!sj) return;
  r.expect_object(*sj, "solver");
  r.warn_unknown(*sj, "solver", {"energy", "weights", "max_iterations", "tolerance", "anderson_history", "sr_alpha",
                                 "ring_radius", "material_lambda", "vertex_stiffness", "vertex_ring_radius"});
  const json& j = *sj;
  if (auto* v = r.find(j, "energy")) {
    const std::string name = r.string(*v, "solver.energy");
    s.solver.energy = r.named("solver.energy", [&] { return energy_variant_from_string(name); });
  }
  if (auto* v = r.find(j, "weights")) {
    const std::string name = r.string(*v, "solver.weights");
    s.solver.weights = r.named("solver.weights", [&] { return weight_policy_from_string(name); });
  }
  if (auto* v = r.find(j, "max_iterations")) s.max_iterations = r.int_value(*v, "solver.max_iterations", 1);
  if (auto* v = r.find(j, "tolerance")) s.tolerance = r.number(*v, "solver.tolerance");
  if (auto* v = r.find(j, "anderson_history")) s.anderson_history = r.int_value(*v, "solver.anderson_history", 0, kMaxAndersonHistory);
  if (auto* v = r.find(j, "sr_alpha")) s.solver.sr_alpha = r.number(*v, "solver.sr_alpha");
  if (auto* v = r.find(j, "ring_radius")) s.solver.ring_radius = r.int_value(*v, "solver.ring_radius", 1, kMaxRingRadius);
  if (auto* v = r.find(j, "material_lambda")) s.solver.material_lambda = r.number(*v, "solver.material_lambda");
  if (auto* v = r.find(j, "vertex_stiffness")) {
    r.array(*v, "solver.vertex_stiffness");
    s.solver.vertex_stiffness.reserve(v->size());
    for (std::size_t i = 0; i < v->size(); ++i)
      s.solver.vertex_stiffness.push_back(r.number((*v)[i], "solver.vertex_stiffness[" + std::to_string(i) + "]"));
  }
  if (auto* v = r.find(j, "vertex_ring_radius")) {
    r.array(*v, "solver.vertex_ring_radius");
    s.solver.vertex_ring_radius.reserve(v->size());
    for (std::size_t i = 0; i < v->size(); ++i)
      s.solver.vertex_ring_radius.push_back(
          r.int_value((*v)[i], "solver.vertex_ring_radius[" + std::to_string(i) + "]", 1, kMaxRingRadius));
  }
}

// `earlier_of_role`: how many groups of each role (anchor, movable) come before this one, for
// the default colour of a group that has none in the file.
HandleGroup parse_group(const Reader& r, const json& gj, std::size_t index, std::array<int, 2>& earlier_of_role) {
  const std::string at = "groups[" + std::to_string(index) + "]";
  r.expect_object(gj, at);
  r.warn_unknown(gj, at, {"name", "role", "translation", "rotation", "pivot", "color", "visible", "vertices"});
  HandleGroup g;
  g.name = r.string(r.require(gj, "name", at), at + ".name");
  const std::string role = r.string(r.require(gj, "role", at), at + ".role");
  g.role = r.named(at + ".role", [&] { return handle_role_from_string(role); });
  g.translation = r.vec3(r.require(gj, "translation", at), at + ".translation");

  const json& q = r.require(gj, "rotation", at);
  r.expect_object(q, at + ".rotation");
  r.warn_unknown(q, at + ".rotation", {"w", "x", "y", "z"});
  const double w = r.number(r.require(q, "w", at + ".rotation"), at + ".rotation.w");
  const double x = r.number(r.require(q, "x", at + ".rotation"), at + ".rotation.x");
  const double y = r.number(r.require(q, "y", at + ".rotation"), at + ".rotation.y");
  const double z = r.number(r.require(q, "z", at + ".rotation"), at + ".rotation.z");
  g.rotation = Eigen::Quaterniond(w, x, y, z);
  // stableNorm: a hand-scaled quaternion (w = 1e200) is a valid rotation whose plain norm overflows.
  const double norm = g.rotation.coeffs().stableNorm();
  if (norm < 1e-6) r.fail(at + ".rotation", "quaternion has zero length");
  // Exactly-saved unit quaternions are within a few ulps of 1 and must stay bit-identical
  // (round trip); anything further off was hand-edited or written by another tool.
  if (std::abs(norm - 1.0) > 1e-9) {
    g.rotation.coeffs() /= norm;
    r.warn(at + ".rotation: quaternion has length " + number(norm) + "; normalised");
  }

  g.pivot = r.vec3(r.require(gj, "pivot", at), at + ".pivot");
  int& earlier = earlier_of_role[g.role == HandleRole::anchor ? 0 : 1];
  g.color = group_role_color(g.role, earlier++);  // none in the file
  if (auto* c = r.find(gj, "color")) g.color = r.vec3(*c, at + ".color");
  if (auto* v = r.find(gj, "visible")) g.visible = r.boolean(*v, at + ".visible");

  const json& verts = r.array(r.require(gj, "vertices", at), at + ".vertices");
  g.vertices.reserve(verts.size());
  for (std::size_t k = 0; k < verts.size(); ++k) {
    const std::string field = at + ".vertices[" + std::to_string(k) + "]";
    const json& v = verts[k];
    if (v.is_number_integer() && !v.is_number_unsigned() && v.get<long long>() < 0)
      r.fail(field, "vertex index " + v.dump() + " is negative");
    // The upper bound is checked by validate_session, with the same message as for a session in memory.
    g.vertices.push_back(static_cast<int>(r.integer(v, field, 0, std::numeric_limits<int>::max())));
  }
  return g;
}

void parse_camera(const Reader& r, const json& root, Session& s) {
  const json* cj = r.find(root, "camera");
  if (!cj || cj->is_null()) return;
  r.expect_object(*cj, "camera");
  r.warn_unknown(*cj, "camera", {"target", "yaw_degrees", "pitch_degrees", "distance", "fov_degrees", "up"});
  SessionCamera c;
  c.target = r.vec3(r.require(*cj, "target", "camera"), "camera.target");
  c.yaw_degrees = r.number(r.require(*cj, "yaw_degrees", "camera"), "camera.yaw_degrees");
  c.pitch_degrees = r.number(r.require(*cj, "pitch_degrees", "camera"), "camera.pitch_degrees");
  // The orbit camera's range (the editor clamps to it as well): a pitch beyond it is what the
  // view shows clamped, so it is read clamped, and render's "camera used" can be used again.
  if (std::abs(c.pitch_degrees) > 89.0 && std::isfinite(c.pitch_degrees)) {
    const double clamped = std::clamp(c.pitch_degrees, -89.0, 89.0);
    r.warn("camera.pitch_degrees: " + exact_number_text(c.pitch_degrees) + " is outside [-89, 89]; read as " +
           number_text(clamped));
    c.pitch_degrees = clamped;
  }
  // A yaw is an angle: read within (-180, 180], so a huge one cannot lose the view to rounding.
  c.yaw_degrees = std::isfinite(c.yaw_degrees) ? std::remainder(c.yaw_degrees, 360.0) : c.yaw_degrees;
  c.distance = r.number(r.require(*cj, "distance", "camera"), "camera.distance");
  c.fov_degrees = r.number(r.require(*cj, "fov_degrees", "camera"), "camera.fov_degrees");
  // Within (0, 180) but outside the range cameras take: read clamped, as the pitch.
  if (c.fov_degrees > 0.0 && c.fov_degrees < 180.0 && (c.fov_degrees < kMinFovDegrees || c.fov_degrees > kMaxFovDegrees)) {
    const double clamped = std::clamp(c.fov_degrees, kMinFovDegrees, kMaxFovDegrees);
    r.warn("camera.fov_degrees: " + exact_number_text(c.fov_degrees) + " is outside [" + number_text(kMinFovDegrees) +
           ", " + number_text(kMaxFovDegrees) + "]; read as " + number_text(clamped));
    c.fov_degrees = clamped;
  }
  if (const json* up = r.find(*cj, "up"); up && !up->is_null()) {  // null: the default, like a missing camera
    const std::string axis = r.string(*up, "camera.up");
    if (axis != "y" && axis != "z")
      r.fail("camera.up", "expected \"y\" or \"z\", got '" + (axis.size() > 16 ? axis.substr(0, 16) + "..." : axis) + "'");
    c.z_up = axis == "z";
  }
  s.camera = c;
}

std::pair<int, int> line_and_column(std::string_view text, std::size_t byte) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < std::min(byte, text.size()); ++i) {
    if (text[i] == '\n') { ++line; column = 1; } else { ++column; }
  }
  return {line, column};
}

// Where `token` stands as a number of its own: outside strings (a name "1e400" is no number),
// and not inside a longer one ("0.2e308" holds "2e308"). npos when nowhere.
std::size_t number_position(std::string_view text, std::string_view token) {
  const auto part_of_number = [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
  };
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;  // the escaped character is part of the string
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
      continue;
    }
    if (text.compare(i, token.size(), token) == 0 && (i == 0 || !part_of_number(text[i - 1])) &&
        (i + token.size() == text.size() || !part_of_number(text[i + token.size()])))
      return i;
  }
  return std::string_view::npos;
}

json parse_json_text(std::string_view text, const std::string& source) {
  // Tracks the keys of every open object so a repeated key is refused rather than silently
  // resolved to whichever copy the parser keeps.
  std::vector<std::set<std::string>> open_keys;
  std::string duplicate;
  bool too_deep = false;
  auto callback = [&](int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        open_keys.emplace_back();
        [[fallthrough]];
      case json::parse_event_t::array_start:
        if (depth >= kMaxDepth) too_deep = true;
        break;
      case json::parse_event_t::object_end:
        if (!open_keys.empty()) open_keys.pop_back();
        break;
      case json::parse_event_t::key:
        if (!open_keys.empty() && !open_keys.back().insert(parsed.get<std::string>()).second && duplicate.empty())
          duplicate = parsed.get<std::string>();
        break;
      default:
        break;
    }
    // Dropping everything below the depth limit keeps a hostile nesting from building a huge tree.
    return !too_deep;
  };
  json root;
  try {
    root = json::parse(text.begin(), text.end(), callback, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    const auto [line, column] = line_and_column(text, e.byte == 0 ? 0 : e.byte - 1);
    std::string what = e.what();
    // nlohmann prefixes "[json.exception.parse_error.101] parse error at line L, column C: ".
    const auto colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    what = with_bad_bytes_escaped(what);  // its "last read: '…'" quotes the file's raw bytes
    std::string hint;
    if (text.find("NaN") != std::string_view::npos || text.find("Infinity") != std::string_view::npos)
      hint = " (NaN and Infinity are not valid JSON numbers)";
    throw InvalidInputError(source + ":" + std::to_string(line) + ":" + std::to_string(column) +
                            ": not valid JSON: " + what + hint);
  } catch (const json::out_of_range& e) {
    // A number past double's range (1e400): nlohmann names the token but not where it is.
    std::string what = e.what();
    const auto open = what.find('\''), close = what.rfind('\'');
    if (e.id == 406 && open != std::string::npos && close > open) {
      const std::string token = what.substr(open + 1, close - open - 1);
      const std::size_t at = number_position(text, token);
      const auto [line, column] = line_and_column(text, at == std::string_view::npos ? 0 : at);
      throw InvalidInputError(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": the number " +
                              token + " is beyond double's range");
    }
    throw InvalidInputError(source + ": not valid JSON: " + what);
  } catch (const json::exception& e) {
    throw InvalidInputError(source + ": not valid JSON: " + std::string(e.what()));
  }
  if (too_deep) throw InvalidInputError(source + ": JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
  if (!duplicate.empty()) throw InvalidInputError(source + ": key '" + duplicate + "' appears twice in one object");
  return root;
}

}  // namespace

std::uint64_t answered_session_hash(const Session& session, bool with_energy) {
  // The mesh by its fingerprint, not by the path's spelling (a folder reached through a link
  // writes another relative path); the pose by its hash (the claim is about that pose).
  Session question = session;
  question.mesh_path = "/mesh";
  const std::uint64_t pose = session.pose ? session.pose->hash : 0;
  // And the energy the claim states (written and read back bit for bit): one edited by hand
  // would be shown as the pose's energy.
  const double energy = session.pose ? session.pose->energy : std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t stated = std::isfinite(energy) && energy >= 0.0 ? std::bit_cast<std::uint64_t>(energy) : ~0ull;
  question.pose.reset();
  question.camera.reset();
  const std::string text = session_to_json(question, "/");
  Fnv1a64 h;
  for (const char c : text) h.add(static_cast<unsigned char>(c), 1);
  h.add(pose, 8);
  if (with_energy) h.add(stated, 8);  // from format 1.3 on
  return h.state;
}

std::string session_to_json(const Session& session, const std::filesystem::path& session_dir) {
  validate_session(session);
  const std::filesystem::path mesh_rel = path_for_file(session.mesh_path, session_dir);
  std::string o;
  o += "{\n";
  o += "  \"format\": " + quoted(kFormatName) + ",\n";
  // The lowest version that holds what the session stores.
  const int minor = session.pose && session.pose->converged                  ? 3
                    : session.pose || (session.camera && session.camera->z_up) ? 1
                                                                               : 0;
  o += "  \"version\": \"" + std::to_string(kMajor) + "." + std::to_string(minor) + "\",\n";
  o += "  \"mesh\": {\n";
  o += "    \"path\": " + quoted(mesh_rel.generic_string()) + ",\n";
  o += "    \"vertex_count\": " + std::to_string(session.fingerprint.vertex_count) + ",\n";
  o += "    \"face_count\": " + std::to_string(session.fingerprint.face_count) + ",\n";
  o += "    \"hash\": \"" + hex64(session.fingerprint.hash) + "\"\n";
  o += "  },\n";
  const SolverSettings& st = session.solver;
  o += "  \"solver\": {\n";
  o += "    \"energy\": " + quoted(to_string(st.energy)) + ",\n";
  o += "    \"weights\": " + quoted(to_string(st.weights)) + ",\n";
  o += "    \"max_iterations\": " + std::to_string(session.max_iterations) + ",\n";
  o += "    \"tolerance\": " + number(session.tolerance) + ",\n";
  o += "    \"anderson_history\": " + std::to_string(session.anderson_history) + ",\n";
  o += "    \"sr_alpha\": " + number(st.sr_alpha) + ",\n";
  o += "    \"ring_radius\": " + std::to_string(st.ring_radius) + ",\n";
  o += "    \"material_lambda\": " + number(st.material_lambda);
  if (!st.vertex_stiffness.empty())
    o += ",\n    \"vertex_stiffness\": " + wrapped_array(st.vertex_stiffness, 8, "    ");
  if (!st.vertex_ring_radius.empty())
    o += ",\n    \"vertex_ring_radius\": " + wrapped_array(st.vertex_ring_radius, 20, "    ");
  o += "\n  },\n";
  o += "  \"groups\": [";
  for (std::size_t gi = 0; gi < session.groups.size(); ++gi) {
    const HandleGroup& g = session.groups[gi];
    // Written as held when it is unit to 1e-9, as the reader keeps it: renormalising an
    // already-unit quaternion moves its last bits, and save -> load -> save must be identical.
    const double norm = g.rotation.norm();
    const Eigen::Quaterniond q = std::abs(norm - 1.0) <= 1e-9 ? g.rotation : g.rotation.normalized();
    o += gi == 0 ? "\n" : ",\n";
    o += "    {\n";
    o += "      \"name\": " + quoted(g.name) + ",\n";
    o += "      \"role\": " + quoted(to_string(g.role)) + ",\n";
    o += "      \"translation\": " + vec3(g.translation) + ",\n";
    o += "      \"rotation\": {\"w\": " + number(q.w()) + ", \"x\": " + number(q.x()) + ", \"y\": " + number(q.y()) +
         ", \"z\": " + number(q.z()) + "},\n";
    o += "      \"pivot\": " + vec3(g.pivot) + ",\n";
    o += "      \"color\": " + vec3(g.color) + ",\n";
    o += std::string("      \"visible\": ") + (g.visible ? "true" : "false") + ",\n";
    o += "      \"vertices\": " + wrapped_array(g.vertices, 20, "      ") + "\n";
    o += "    }";
  }
  o += session.groups.empty() ? "]" : "\n  ]";
  if (session.pose) {
    o += ",\n  \"pose\": {\n";
    o += "    \"path\": " + quoted(path_for_file(session.pose->path, session_dir).generic_string()) + ",\n";
    o += "    \"hash\": \"" + hex64(session.pose->hash) + "\"";
    if (session.pose->converged) {
      o += ",\n    \"converged\": {\"session_hash\": \"" + hex64(answered_session_hash(session)) + "\"";
      if (std::isfinite(session.pose->energy) && session.pose->energy >= 0.0)
        o += ", \"energy\": " + number(session.pose->energy);
      o += "}";
    }
    o += "\n  }";
  }
  if (session.camera) {
    const SessionCamera& c = *session.camera;
    o += ",\n  \"camera\": {\n";
    o += "    \"target\": " + vec3(c.target) + ",\n";
    o += "    \"yaw_degrees\": " + number(c.yaw_degrees) + ",\n";
    o += "    \"pitch_degrees\": " + number(c.pitch_degrees) + ",\n";
    o += "    \"distance\": " + number(c.distance) + ",\n";
    o += "    \"fov_degrees\": " + number(c.fov_degrees) + (c.z_up ? ",\n    \"up\": \"z\"\n" : "\n");
    o += "  }";
  }
  o += "\n}\n";
  return o;
}

Session parse_session(std::string_view text, const std::string& source, const std::filesystem::path& session_dir,
                      std::vector<std::string>* warnings) {
  // JSON text has no NUL byte; the JSON parser reads one as the end of the input, and says so.
  refuse_nul_bytes(text, source, "a session (JSON text)");
  const json root = parse_json_text(text, source);
  Reader r{source, warnings};
  if (!root.is_object()) r.fail("(top level)", "expected a JSON object, got " + type_of(root));
  const json* format = r.find(root, "format");
  if (!format || !format->is_string() || format->get<std::string>() != kFormatName)
    r.fail("format", std::string("missing or wrong: this is not an arapedit session (expected \"format\": \"") +
                         kFormatName + "\")");
  int major = 0, minor = 0;
  parse_version(r, root, major, minor);
  r.file_minor = minor;
  Session s;
  r.unread = &s.unread_fields;
  r.warn_unknown(root, "", {"format", "version", "mesh", "solver", "groups", "pose", "camera"});

  parse_mesh(r, root, session_dir, s);
  parse_solver(r, root, s);
  const json& groups = r.array(r.require(root, "groups", ""), "groups");
  s.groups.reserve(groups.size());
  std::array<int, 2> earlier_of_role{};
  for (std::size_t gi = 0; gi < groups.size(); ++gi)
    s.groups.push_back(parse_group(r, groups[gi], gi, earlier_of_role));
  // Read as they are (sessions from other tools), but said: messages and the editor's history
  // name groups by name.
  for (std::size_t gi = 0; gi < s.groups.size(); ++gi) {
    const std::string& name = s.groups[gi].name;
    const std::string at = "groups[" + std::to_string(gi) + "].name";
    if (trim_blanks(name).empty()) {
      r.warn(at + ": blank");
      continue;
    }
    for (std::size_t earlier = 0; earlier < gi; ++earlier)
      if (s.groups[earlier].name == name) {
        r.warn(at + ": '" + name + "' is also groups[" + std::to_string(earlier) + "]'s name");
        break;
      }
  }
  parse_pose_reference(r, root, session_dir, s);
  const std::optional<std::uint64_t> converged_for = parse_pose_convergence(r, root, s);
  parse_camera(r, root, s);
  try {
    validate_session(s);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(source + ": " + e.what());
  }
  // Not an error when it differs: the file was edited since the save, and the pose is a start.
  // Said, though: a claim that no longer holds reads otherwise like a pose saved mid-solve.
  if (converged_for) {
    // Format 1.2's claims were hashed without their energy (deform, render and the editor check
    // a stated energy against the pose's anyway).
    s.pose->converged = *converged_for == answered_session_hash(s, /*with_energy=*/r.file_minor >= 3);
    if (!s.pose->converged)
      r.warn("pose.converged: the session was edited since its pose was saved converged (its settings, groups, mesh "
             "or the energy stated); the claim is ignored (the pose is only where the solve starts)");
  }
  if (!s.pose || !s.pose->converged) {
    if (s.pose) s.pose->energy = std::numeric_limits<double>::quiet_NaN();
  }
  return s;
}

Session read_session(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  // A mesh named where a session belongs: said as such, not as the JSON error its first byte
  // makes (a JSON object under a mesh's name still reads: the content decides).
  const std::string extension = ascii_lower(path.extension().string());
  const auto& meshes = supported_mesh_extensions();
  const bool mesh_named = std::find(meshes.begin(), meshes.end(), extension) != meshes.end();
  const std::string text = read_regular_file(path, [&](std::string_view head) {
    const std::size_t first = head.find_first_not_of(" \t\r\n");
    if (mesh_named && first != std::string_view::npos && head[first] != '{')
      throw InvalidInputError(path.string() + ": a mesh (" + extension +
                              "), not a session: a session is the JSON file that names a mesh and its handle groups "
                              "(saved by the editor, or made by `arapedit session import`)");
    refuse_nul_bytes(head, path.string(), "a session (JSON text)");
  });
  return parse_session(text, path.string(), path.parent_path(), warnings);
}

Session load_session(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  Session s = read_session(path, warnings);
  std::error_code ec;
  const std::filesystem::file_status mesh_status = std::filesystem::status(s.mesh_path, ec);
  if (!std::filesystem::is_regular_file(mesh_status))
    throw MeshMissingError(path.string() + ": mesh.path: '" + s.mesh_path.string() + "' " +
                  (ec && ec != std::errc::no_such_file_or_directory ? "cannot be read (" + ec.message() + ")"
                   : !std::filesystem::exists(mesh_status)          ? std::string("does not exist")
                   : std::filesystem::is_directory(mesh_status)     ? std::string("is a directory, not a mesh file")
                                                                    : std::string("is not a regular file")) +
                  " (paths are relative to the session file's folder; if the mesh moved, `arapedit session relink " +
                  path.string() + " --mesh NEW.obj` points the session at it)",
                  s.mesh_path);
  return s;
}

void check_session_savable(const std::filesystem::path& path, const Session& session) {
  try {
    validate_session(session);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(path.string() + ": not saved: " + e.what());
  }
}

void save_session(const std::filesystem::path& path, const Session& session) {
  std::string text;
  try {
    text = session_to_json(session, path.parent_path());
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(path.string() + ": not saved: " + e.what());
  }
  write_file_atomically(path, text);
}

LoadedSession open_session_with_mesh(const std::filesystem::path& path, MeshChange change) {
  LoadedSession out;
  out.session = load_session(path, &out.warnings);
  MeshReadReport report;
  out.mesh = read_mesh(out.session.mesh_path, &report);
  for (auto& w : report.warnings) out.warnings.push_back(out.session.mesh_path.string() + ": " + w);
  const MeshFingerprint actual = fingerprint_of(out.mesh);
  if (actual != out.session.fingerprint) {
    // The same vertex count: likely the same mesh edited, which a relink takes as it is.
    const bool relinkable = actual.vertex_count == out.session.fingerprint.vertex_count;
    if (relinkable && change == MeshChange::take_as_is) {
      out.relink_notes.push_back("took " + out.session.mesh_path.string() +
                             " as it is: save to keep the session linked to it (it has " + describe(actual) +
                             "; the session was made for " + describe(out.session.fingerprint) + ")");
      relink_session(out.session, out.session.mesh_path, actual, out.relink_notes);
      out.relinked = true;
      return out;
    }
    const std::string way_out =
        relinkable ? "restore it, or, if its vertices are the same ones in the same order, take it as it is with `arapedit "
                     "session relink " + path.string() + " --mesh " + out.session.mesh_path.string() + "`"
                   : "restore it, or, for another mesh, make the groups again (or import a .sel or .dmat "
                     "selection made for it)";
    throw MeshMismatchError("session " + path.string() + " was made for a mesh with " +
                                describe(out.session.fingerprint) + ", but " + out.session.mesh_path.string() +
                                " has " + describe(actual) + "; the mesh was edited or replaced (" + way_out + ")",
                            relinkable);
  }
  out.pose = read_session_pose(path, out.session, out.mesh.V, out.warnings);
  return out;
}

LoadedSession open_session_with_mesh_at(const std::filesystem::path& path, const std::filesystem::path& mesh_path) {
  LoadedSession out;
  out.session = read_session(path, &out.warnings);
  MeshReadReport report;
  out.mesh = read_mesh(mesh_path, &report);
  for (auto& w : report.warnings) out.warnings.push_back(mesh_path.string() + ": " + w);
  const MeshFingerprint actual = fingerprint_of(out.mesh);
  const std::filesystem::path named = out.session.mesh_path;
  const MeshFingerprint made_for = out.session.fingerprint;
  if (actual != made_for) {
    relink_session(out.session, mesh_path, actual, out.relink_notes);  // throws for another vertex count
    out.relink_notes.insert(out.relink_notes.begin(),
                            "took " + mesh_path.string() + " as the session's mesh (it named " + named.string() +
                                "): save to keep the session linked to it (it has " + describe(actual) +
                                "; the session was made for " + describe(made_for) + ")");
    out.relinked = true;
    return out;
  }
  // The same mesh: the pose saved for it still applies. Elsewhere than the session says, it is
  // relinked; the very file it names is an ordinary open.
  std::error_code ec;
  if (!std::filesystem::equivalent(named, mesh_path, ec)) {
    out.session.mesh_path = std::filesystem::absolute(mesh_path);
    out.relink_notes.push_back("the session's mesh is now " + mesh_path.string() + " (it named " + named.string() +
                               "): save to keep the session linked to it");
    out.relinked = true;
  }
  out.pose = read_session_pose(path, out.session, out.mesh.V, out.warnings);
  return out;
}

void relink_session(Session& session, const std::filesystem::path& mesh_path, const MeshFingerprint& actual,
                    std::vector<std::string>& warnings) {
  if (actual.vertex_count != session.fingerprint.vertex_count)
    throw MeshMismatchError(mesh_path.string() + ": " + count_text(actual.vertex_count, "vertex", "vertices") +
                                ", but the session's groups name vertices of a mesh with " +
                                std::to_string(session.fingerprint.vertex_count) +
                                ": relinking keeps vertex indices, so the vertex count must match (for another "
                                "mesh, make the groups again, or import a .sel or .dmat selection made for it)",
                            false);
  if (actual.face_count != session.fingerprint.face_count)
    warnings.push_back(mesh_path.string() + " has " + std::to_string(actual.face_count) +
                       " faces where the session's mesh had " + std::to_string(session.fingerprint.face_count) +
                       ": the groups keep their vertex indices, check that they still mark the same parts");
  if (session.pose) {
    warnings.push_back("the pose saved for the old mesh (" + session.pose->path.string() +
                       ") is not carried over: solves start from rest");
    session.pose.reset();
  }
  session.mesh_path = std::filesystem::absolute(mesh_path);
  session.fingerprint = actual;
}

std::optional<Eigen::MatrixX3d> read_session_pose(const std::filesystem::path& session_path, const Session& session,
                                                  const Eigen::MatrixX3d& rest, std::vector<std::string>& warnings) {
  if (!session.pose) return std::nullopt;
  // The pose is a starting point, not part of the work: a bad one costs only a solve from rest.
  try {
    Eigen::MatrixX3d pose = read_pose_file(session.pose->path, static_cast<int>(rest.rows()), session.pose->hash);
    // Finite but absurd (a bit flipped in an exponent, a hand-made file) would overflow the
    // energy's squares: farther than a million mesh sizes from the mesh is damage, not a pose.
    if (rest.rows() > 0) {
      const BoundingBox box = bounding_box(rest);
      for (Eigen::Index v = 0; v < pose.rows(); ++v)
        if (const std::string far = too_far_from_mesh(pose.row(v).transpose(), box); !far.empty())
          throw InvalidInputError(session.pose->path.string() + ": vertex " + std::to_string(v) + " lies " + far +
                                  ": the file is damaged");
    }
    return pose;
  } catch (const std::exception& e) {
    warnings.push_back(session_path.string() + ": its pose (\"pose\".\"path\"): " + e.what() +
                       "; the pose is solved from rest");
    return std::nullopt;
  }
}

}  // namespace arapedit
