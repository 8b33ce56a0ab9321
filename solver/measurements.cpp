#include "measurements.hpp"

#include <cmath>
#include <limits>

#include "simulation.hpp"

namespace hvi {

namespace {
int find_part(const Scene& scene, const char* name) {
  for (std::size_t i = 0; i < scene.parts.size(); ++i)
    if (scene.parts[i].name == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

Measurements measure(const Simulation& sim) {
  Measurements m;
  const Scene& scene = sim.scene();
  const NodeStore& nodes = sim.nodes();
  const ElementStore& elems = sim.elements();
  const int projectile = find_part(scene, "projectile");
  const int target = find_part(scene, "target");
  if (projectile >= 0) {
    // Residual velocity: axial velocity of the projectile's centre of mass (true ring masses), as %
    // of the impact speed, positive along the impact direction.
    double mass = 0, momentum = 0;
    for (int n = 0; n < nodes.size(); ++n)
      if (nodes.part[n] == projectile) { mass += nodes.mass[n]; momentum += nodes.mass[n] * nodes.vz[n]; }
    const PartSpec& p = scene.parts[projectile];
    const double speed = std::hypot(p.velocity_r, p.velocity_z);
    if (mass > 0 && speed > 0) m.residual_velocity_pct = 100.0 * (momentum / mass) * (p.velocity_z < 0 ? -1.0 : 1.0) / speed;
  }
  if (target >= 0) {
    // Hole diameter: twice the smallest radius reached by remaining target elements (their nodes).
    double r_min = std::numeric_limits<double>::max();
    for (int e = 0; e < elems.size(); ++e)
      if (elems.part[e] == target)
        for (int n : elems.nodes[e]) r_min = std::min(r_min, nodes.r[n]);
    if (r_min < std::numeric_limits<double>::max()) m.hole_diameter_mm = 2e3 * r_min;
  }
  return m;
}

}  // namespace hvi
