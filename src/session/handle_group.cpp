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

namespace {
// Hues that read well on the clay surface and stay apart from the selection's yellow-white.
// Each role's first colour is the demo sessions' (base and root blue, the arm tip orange).
constexpr double kAnchorPalette[][3] = {{0.35, 0.45, 0.85}, {0.16, 0.62, 0.92}, {0.50, 0.38, 0.85}, {0.12, 0.70, 0.75}};
constexpr double kMovablePalette[][3] = {{0.95, 0.55, 0.10}, {0.20, 0.75, 0.35}, {0.85, 0.30, 0.75},
                                         {0.90, 0.80, 0.15}, {0.90, 0.32, 0.35}, {0.60, 0.82, 0.20}};

template <std::size_t N>
Eigen::Vector3d palette_entry(const double (&palette)[N][3], int index) {
  const auto& c = palette[static_cast<std::size_t>(std::max(index, 0)) % N];
  return {c[0], c[1], c[2]};
}

template <std::size_t N>
bool in_palette(const double (&palette)[N][3], const Eigen::Vector3d& color) {
  return std::any_of(std::begin(palette), std::end(palette),
                     [&](const double (&c)[3]) { return color == Eigen::Vector3d(c[0], c[1], c[2]); });
}
// The defaults before colours followed roles (one palette for all, anchors made in the editor
// red): a group saved with one of them is recoloured by a role switch too.
constexpr double kEarlierDefaults[][3] = {{0.93, 0.33, 0.29}, {0.16, 0.55, 0.95}, {0.95, 0.55, 0.10},
                                          {0.20, 0.75, 0.35}, {0.80, 0.30, 0.85}, {0.95, 0.80, 0.15},
                                          {0.10, 0.75, 0.80}, {0.90, 0.35, 0.45}, {0.55, 0.45, 0.95}};
}  // namespace

Eigen::Vector3d group_role_color(HandleRole role, int index_within_role) {
  return role == HandleRole::anchor ? palette_entry(kAnchorPalette, index_within_role)
                                    : palette_entry(kMovablePalette, index_within_role);
}

Eigen::Vector3d unused_role_color(HandleRole role, const std::vector<HandleGroup>& groups, int except) {
  const auto worn = [&](const Eigen::Vector3d& color) {
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (static_cast<int>(g) != except && groups[g].color == color) return true;
    return false;
  };
  const int entries = role == HandleRole::anchor ? static_cast<int>(std::size(kAnchorPalette))
                                                 : static_cast<int>(std::size(kMovablePalette));
  for (int i = 0; i < entries; ++i)
    if (const Eigen::Vector3d c = group_role_color(role, i); !worn(c)) return c;
  int with_role = 0;
  for (std::size_t g = 0; g < groups.size(); ++g)
    with_role += static_cast<int>(g) != except && groups[g].role == role ? 1 : 0;
  return group_role_color(role, with_role);
}

bool is_role_default_color(HandleRole role, const Eigen::Vector3d& color) {
  return in_palette(kEarlierDefaults, color) ||
         (role == HandleRole::anchor ? in_palette(kAnchorPalette, color) : in_palette(kMovablePalette, color));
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
