#pragma once
// Shared scene builders for the verification tests: small programmatic scenes, so each test states
// its geometry next to the closed form it checks.
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "material_io.hpp"
#include "scene.hpp"

namespace hvi::test {

inline Material aa6061() { return load_material("aa6061-t6"); }

// Breathing mode of a thin free ring of radius R (plane stress in the hoop direction): only the
// hoop terms restore it, r(t) oscillates at omega = sqrt(E/rho)/R, so T = 2 pi R / sqrt(E/rho).
inline double ring_breathing_period(double radius, const Material& m) {
  return 2 * std::numbers::pi * radius / std::sqrt(m.youngs_modulus / m.density);
}

// The times at which a sampled signal v(t) crosses zero downwards (v > 0 then v <= 0), each
// interpolated linearly between its two samples: one period apart for an oscillation.
inline std::vector<double> downward_zero_crossings(const std::vector<double>& t, const std::vector<double>& v) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i - 1] > 0 && v[i] <= 0) crossings.push_back(t[i - 1] + v[i - 1] / (v[i - 1] - v[i]) * (t[i] - t[i - 1]));
  return crossings;
}

// First time a sampled signal v(t) reaches `level` (linear interpolation between samples), or -1.
inline double crossing_time(const std::vector<double>& t, const std::vector<double>& v, double level) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if ((v[i - 1] - level) * (v[i] - level) <= 0 && v[i] != v[i - 1])
      return t[i - 1] + (level - v[i - 1]) / (v[i] - v[i - 1]) * (t[i] - t[i - 1]);
  return -1;
}

inline PartSpec block(const std::string& name, double r0_mm, double r1_mm, double z0_mm, double z1_mm, int cells_r,
                      int cells_z, EosKind eos, StrengthKind strength) {
  PartSpec p;
  p.name = name;
  p.material_name = "aa6061-t6";
  p.material = aa6061();
  p.eos = eos;
  p.strength = strength;
  p.shape = Shape::block;
  p.r_min = r0_mm * 1e-3;
  p.r_max = r1_mm * 1e-3;
  p.z_min = z0_mm * 1e-3;
  p.z_max = z1_mm * 1e-3;
  p.cells_r = cells_r;
  p.cells_z = cells_z;
  return p;
}

inline Scene blocks_scene(const std::string& name, double end_us) {
  Scene s;
  s.name = name;
  s.time.relative_to_impact = false;
  s.time.end = end_us * 1e-6;
  s.time.history_interval = 0.0;  // every step: the tests read histories
  s.output.hdf5 = false;
  return s;
}

}  // namespace hvi::test
