#include "mesh_rule.hpp"

#include <algorithm>
#include <cmath>

#include "printf_string.hpp"

namespace hvi {
namespace {

// The grid campaign inputs are written on (diameters, sizes): rounded, a resolved scene (and so its
// key) is the same for the same request.
constexpr double grid_mm = 1e-4;

double on_grid(double x) { return std::max(grid_mm, std::round(x / grid_mm) * grid_mm); }

}  // namespace

double projectile_mesh_mm(const MeshRule& rule, double diameter_mm) {
  if (rule.projectile_elements_per_diameter <= 0) return on_grid(rule.shield_mesh_mm);
  return on_grid(std::min(rule.shield_mesh_mm, diameter_mm / rule.projectile_elements_per_diameter));
}

void apply_mesh_rule(nlohmann::json& scene, const MeshRule& rule, double diameter_mm) {
  scene["mesh"]["size_mm"] = on_grid(rule.shield_mesh_mm);
  scene["mesh"]["projectile_size_mm"] = projectile_mesh_mm(rule, diameter_mm);
}

MeshRule finer_mesh(const MeshRule& rule) {
  MeshRule finer = rule;
  finer.shield_mesh_mm = on_grid(rule.shield_mesh_mm / 2);
  return finer;
}

std::string projectile_rule_text(const MeshRule& rule) {
  if (rule.projectile_elements_per_diameter <= 0) return printf_string("%g mm (the shield mesh)", rule.shield_mesh_mm);
  return printf_string("min(%g mm, d / %g)", rule.shield_mesh_mm, rule.projectile_elements_per_diameter);
}

}  // namespace hvi
