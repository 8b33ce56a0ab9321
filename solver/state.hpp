#pragma once
// Solver state, structure-of-arrays: one store per location (STYLE.md §2).
#include <array>
#include <cstdint>
#include <vector>

namespace hvi {

enum NodeConstraint : std::uint8_t {
  kFreeNode = 0,
  kFixRadial = 1,  // v_r = 0: symmetry axis, or a laterally confined part
  kFixAxial = 2,   // v_z = 0: plate edge held in the impact direction
};

struct NodeStore {
  std::vector<double> r, z;            // position x^n
  std::vector<double> vr, vz;          // velocity v^{n-1/2}, then v^{n+1/2} after the update
  std::vector<double> fr, fz;          // total force (internal + hourglass + contact), per radian
  std::vector<double> fr_hourglass, fz_hourglass;  // the hourglass share, for the energy ledger
  std::vector<double> fr_contact, fz_contact;      // the contact share, for the energy ledger
  std::vector<double> mass;            // ring mass per radian
  std::vector<int> part;
  std::vector<std::uint8_t> constraint;

  int size() const { return static_cast<int>(r.size()); }
  void resize(int n) {
    for (auto* v : {&r, &z, &vr, &vz, &fr, &fz, &fr_hourglass, &fz_hourglass, &fr_contact, &fz_contact, &mass})
      v->assign(n, 0.0);
    part.assign(n, 0);
    constraint.assign(n, kFreeNode);
  }
};

struct ElementStore {
  std::vector<std::array<int, 4>> nodes;
  std::vector<int> part;
  // deviatoric stress, pressure, viscosity
  std::vector<double> s_rr, s_zz, s_tt, s_rz;
  std::vector<double> pressure, viscosity;
  // thermodynamic state
  std::vector<double> energy;          // internal energy per radian (J/rad)
  std::vector<double> plastic_strain, temperature;
  std::vector<double> mass;            // per radian, constant (Lagrangian)
  std::vector<double> volume0, volume; // Int r dA: initial and current
  std::vector<double> sound_speed;     // from the EOS tangent, for viscosity, hourglass, dt

  int size() const { return static_cast<int>(nodes.size()); }
  void resize(int n) {
    nodes.assign(n, {0, 0, 0, 0});
    part.assign(n, 0);
    for (auto* v : {&s_rr, &s_zz, &s_tt, &s_rz, &pressure, &viscosity, &energy, &plastic_strain, &temperature,
                    &mass, &volume0, &volume, &sound_speed})
      v->assign(n, 0.0);
  }
};

}  // namespace hvi
