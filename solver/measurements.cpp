#include "measurements.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "outcome.hpp"

namespace hvi {

namespace {

int find_part(const Scene& scene, const char* name) {
  for (std::size_t i = 0; i < scene.parts.size(); ++i)
    if (scene.parts[i].name == name) return static_cast<int>(i);
  return -1;
}

// Mass-weighted percentile of values (weights > 0): the smallest value below which `fraction` of
// the weight lies.
double weighted_percentile(std::vector<std::pair<double, double>> value_weight, double fraction) {
  std::sort(value_weight.begin(), value_weight.end());
  double total = 0;
  for (const auto& [v, w] : value_weight) total += w;
  double acc = 0;
  for (const auto& [v, w] : value_weight) {
    acc += w;
    if (acc >= fraction * total) return v;
  }
  return value_weight.empty() ? 0.0 : value_weight.back().first;
}

}  // namespace

double leading_half_velocity(std::vector<MassPiece>& pieces, double mass) {
  std::sort(pieces.begin(), pieces.end(), [](const MassPiece& a, const MassPiece& b) { return a.advance > b.advance; });
  double lead_mass = 0, lead_momentum = 0;
  for (const MassPiece& q : pieces) {
    // A node whose elements have all converted carries no mass but keeps moving with the last
    // velocity it had: it may lead without counting (it once ended the sum at zero mass, 0/0).
    if (!(q.mass > 0.0)) continue;
    const double share = std::min(q.mass, 0.5 * mass - lead_mass);
    if (share <= 0.0) break;
    lead_mass += share;
    lead_momentum += share * q.velocity;
  }
  return lead_momentum / lead_mass;
}

CloudFront cloud_front(const std::vector<CloudPiece>& particles, double projectile_diameter) {
  CloudFront c;
  if (particles.size() < 10) return c;
  std::vector<std::pair<double, double>> advance;  // (advance, mass)
  for (const CloudPiece& q : particles) advance.push_back({q.advance, q.mass});
  const double front = weighted_percentile(advance, 0.98);
  // The leading material: the particles at or ahead of that front (at least one, the front's own).
  double lead_mass = 0, lead_momentum = 0;
  for (const CloudPiece& q : particles)
    if (q.advance >= front) {
      lead_mass += q.mass;
      lead_momentum += q.mass * q.velocity;
    }
  if (lead_mass > 0) c.front_velocity = lead_momentum / lead_mass;
  std::vector<std::pair<double, double>> disc;  // (radius, mass)
  for (const CloudPiece& q : particles)
    if (q.advance >= front - projectile_diameter) disc.push_back({q.radius, q.mass});
  if (disc.size() >= 10) c.disc_radius = weighted_percentile(disc, 0.95);
  return c;
}

Measurements measure(const Scene& scene, const State& s) {
  Measurements m;
  const NodeStore& nodes = s.nodes;
  const ElementStore& elems = s.elems;
  const ParticleStore& particles = s.particles;
  const int projectile = find_part(scene, "projectile");
  // The struck plate: a single target, or a Whipple shield's bumper.
  const int target = find_part(scene, "target") >= 0 ? find_part(scene, "target") : find_part(scene, "bumper");
  if (projectile >= 0) {
    const PartSpec& p = scene.parts[projectile];
    const double speed = std::hypot(p.velocity_r, p.velocity_z);
    const double direction = p.velocity_z < 0 ? -1.0 : 1.0;
    // Centre-of-mass velocity and the residual velocity of SPEC §4 (docs/measurements.md): all
    // projectile material — nodes of remaining elements and particles, true ring masses — as
    // (distance along the impact direction, mass, axial velocity); the residual is the
    // mass-weighted mean velocity of the leading half of the mass, the item that straddles the
    // half counted with the share of its mass that falls inside it.
    std::vector<MassPiece> pieces;
    double mass = 0, momentum = 0, particle_mass = 0;
    for (int n = 0; n < nodes.size(); ++n)
      if (nodes.part[n] == projectile) pieces.push_back({direction * nodes.z[n], nodes.mass[n], nodes.vz[n]});
    for (int i = 0; i < particles.size(); ++i)
      if (particles.part[i] == projectile) {
        pieces.push_back({direction * particles.z[i], particles.mass[i], particles.vz[i]});
        particle_mass += particles.mass[i];
      }
    for (const MassPiece& q : pieces) {
      mass += q.mass;
      momentum += q.mass * q.velocity;
    }
    if (mass > 0 && speed > 0) {
      m.com_velocity_pct = 100.0 * direction * (momentum / mass) / speed;
      m.residual_velocity_pct = 100.0 * direction * leading_half_velocity(pieces, mass) / speed;
    }

    // Converted mass: % of the projectile's mass that became particles by a failure criterion or
    // by folding, and % of that which failed by temperature.
    double initial = 0;
    for (int e = 0; e < elems.size(); ++e)
      if (elems.part[e] == projectile) initial += elems.mass[e];
    if (initial > 0) {
      m.converted_pct = 100.0 * particle_mass / initial;
      if (particle_mass > 0)
        m.converted_by_temperature_pct = 100.0 * s.converted_mass(projectile, FailureMode::temperature) / particle_mass;
    }

    // Debris-cloud diameter (docs/measurements.md): the cloud's front is where 98% of the
    // projectile particle mass lies behind (robust to a few stray particles); the disc is the
    // projectile particles within one projectile diameter D behind that front; its diameter is
    // twice the radius containing 95% of their mass. Needs at least 10 particles in the disc.
    std::vector<CloudPiece> cloud;
    for (int i = 0; i < particles.size(); ++i)
      if (particles.part[i] == projectile)
        cloud.push_back({direction * particles.z[i], particles.r[i], particles.mass[i], particles.vz[i]});
    const CloudFront front = cloud_front(cloud, p.diameter);
    if (front.front_velocity && speed > 0) m.front_velocity_pct = 100.0 * direction * *front.front_velocity / speed;
    if (front.disc_radius) m.cloud_diameter_mm = 2e3 * *front.disc_radius;
  }
  if (target >= 0) {
    // Hole diameter: twice the smallest radial distance from the axis to the plate's remaining
    // elements in the final state. "The plate" is the set of live elements connected through
    // shared nodes to its held outer edge (plate_body): a fragment travelling with the debris
    // cloud is not the plate, and does not close the hole.
    const std::vector<char> body = plate_body(scene, s, target);
    double r_min = std::numeric_limits<double>::max();
    for (int e = 0; e < elems.size(); ++e)
      if (body[e])
        for (int n : elems.nodes[e]) r_min = std::min(r_min, nodes.r[n]);
    if (r_min < std::numeric_limits<double>::max()) m.hole_diameter_mm = 2e3 * r_min;
  }
  return m;
}

}  // namespace hvi
