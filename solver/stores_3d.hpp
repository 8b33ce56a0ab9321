#pragma once
// The 3D formulation's stores (issue 15): nodes, 8-node hexahedra and DES spheres,
// structure-of-arrays like the axisymmetric stores (stores.hpp), with true masses and volumes
// where those are per radian. The State3 (state_3d.hpp) holds them.
#include <array>
#include <cstdint>
#include <vector>

#include "stores.hpp"
#include "strength.hpp"

namespace hvi {

// Velocity components held at zero: a symmetry plane (x = 0, y = 0 for a quarter model of a
// normal impact, y = 0 for the half model of an oblique one), a confined side, a rigid wall.
enum NodeConstraint3 : std::uint8_t { kFree3 = 0, kFixX = 1, kFixY = 2, kFixZ = 4 };

struct NodeStore3 {
  std::vector<double> x, y, z;  // position x^n
  std::vector<double> vx, vy, vz;  // v^{n-1/2}, then v^{n+1/2} after the update
  std::vector<double> fx, fy, fz;  // total force
  std::vector<double> fx_hourglass, fy_hourglass, fz_hourglass;  // its hourglass share
  std::vector<double> fx_contact, fy_contact, fz_contact;  // its contact share
  std::vector<double> mass;
  std::vector<int> part;
  std::vector<std::uint8_t> constraint;

  int size() const { return static_cast<int>(x.size()); }
  void resize(int n) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &fx_hourglass, &fy_hourglass, &fz_hourglass, &fx_contact,
                    &fy_contact, &fz_contact, &mass})
      v->assign(n, 0.0);
    part.assign(n, 0);
    constraint.assign(n, kFree3);
  }
};

struct HexElementStore {
  std::vector<std::array<int, 8>> nodes;
  std::vector<int> part;
  std::vector<std::uint8_t> alive;
  std::vector<double> s_xx, s_yy, s_zz, s_xy, s_yz, s_zx;  // deviatoric stress
  std::vector<double> pressure, viscosity;
  std::vector<double> energy;  // internal energy (J)
  std::vector<double> plastic_strain, temperature, damage;
  std::vector<double> mass, volume0, volume;
  std::vector<double> sound_speed;

  int size() const { return static_cast<int>(nodes.size()); }
  void resize(int n) {
    nodes.assign(n, {});
    part.assign(n, 0);
    alive.assign(n, 1);
    for (auto* v : {&s_xx, &s_yy, &s_zz, &s_xy, &s_yz, &s_zx, &pressure, &viscosity, &energy, &plastic_strain,
                    &temperature, &damage, &mass, &volume0, &volume, &sound_speed})
      v->assign(n, 0.0);
  }
};

// The current positions of a hexahedron's eight nodes.
inline void hex_positions(const NodeStore3& nodes, const std::array<int, 8>& nd, double x[8], double y[8],
                          double z[8]) {
  for (int i = 0; i < 8; ++i) {
    x[i] = nodes.x[nd[i]];
    y[i] = nodes.y[nd[i]];
    z[i] = nodes.z[nd[i]];
  }
}

inline DeviatoricState3 deviatoric_state_of(const HexElementStore& e, int i) {
  return {e.s_xx[i], e.s_yy[i], e.s_zz[i], e.s_xy[i], e.s_yz[i], e.s_zx[i], e.plastic_strain[i], e.temperature[i]};
}
inline void store_deviatoric_state(HexElementStore& e, int i, const DeviatoricState3& st) {
  e.s_xx[i] = st.s_xx;
  e.s_yy[i] = st.s_yy;
  e.s_zz[i] = st.s_zz;
  e.s_xy[i] = st.s_xy;
  e.s_yz[i] = st.s_yz;
  e.s_zx[i] = st.s_zx;
  e.plastic_strain[i] = st.plastic_strain;
  e.temperature[i] = st.temperature;
}

// Discrete particles made from failed hexahedra (SPEC §1, DES): rigid spheres of the element's
// mass at its centroid, interacting only through contact (particle_contact_3d.hpp).
struct ParticleStore3 {
  std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz;
  std::vector<double> mass, radius;
  std::vector<double> energy, temperature;  // carried from the element (J, K)
  std::vector<int> part, element;
  std::vector<FailureMode> mode;
  int size() const { return static_cast<int>(x.size()); }
};

}  // namespace hvi
