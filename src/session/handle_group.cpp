#include <algorithm>
#include <iterator>
#include <string>

#include "geometry/errors.h"
#include "session/session.h"

namespace arapedit {

const char* to_string(HandleRole role) {
  switch (role) {
    case HandleRole::anchor: return "anchor";
    case HandleRole::movable: return "movable";
  }
  return "movable";
}

Eigen::Vector3d group_palette_color(int index) {
  // Distinct hues that read well on the clay surface.
  static const Eigen::Vector3d kPalette[] = {{0.16, 0.55, 0.95}, {0.95, 0.55, 0.10}, {0.20, 0.75, 0.35},
                                             {0.80, 0.30, 0.85}, {0.95, 0.80, 0.15}, {0.10, 0.75, 0.80},
                                             {0.90, 0.35, 0.45}, {0.55, 0.45, 0.95}};
  return kPalette[static_cast<std::size_t>(std::max(index, 0)) % std::size(kPalette)];
}

HandleRole handle_role_from_string(std::string_view name) {
  if (name == "anchor") return HandleRole::anchor;
  if (name == "movable") return HandleRole::movable;
  throw InvalidInputError("unknown handle role '" + std::string(name) + "' (expected 'anchor' or 'movable')");
}

Eigen::Vector3d HandleGroup::target_of(const Eigen::Vector3d& rest) const {
  if (role == HandleRole::anchor) return rest;
  // Exact for an unrotated group: pivot + (p − pivot) would round p.
  if (rotation.coeffs() == Eigen::Quaterniond::Identity().coeffs()) return rest + translation;
  // Normalised here so a slightly drifted quaternion (from accumulated UI rotations) never scales.
  return pivot + rotation.normalized().toRotationMatrix() * (rest - pivot) + translation;
}

}  // namespace arapedit
