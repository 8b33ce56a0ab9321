#pragma once
// The solver's three stores, structure-of-arrays: one store per location (STYLE.md §2). The State
// (state.hpp) holds them with everything else a run carries from one cycle to the next.
#include <array>
#include <cstdint>
#include <vector>

namespace hvi {

enum NodeConstraint : std::uint8_t {
  kFreeNode = 0,
  kFixRadial = 1,  // v_r = 0: symmetry axis, or a laterally confined part
  kFixAxial = 2,  // v_z = 0: plate edge held in the impact direction
};

struct NodeStore {
  std::vector<double> r, z;  // position x^n
  std::vector<double> vr, vz;  // velocity v^{n-1/2}, then v^{n+1/2} after the update
  std::vector<double> fr, fz;  // total force (internal + hourglass + contact), per radian
  std::vector<double> fr_hourglass, fz_hourglass;  // the hourglass share, for the energy ledger
  std::vector<double> fr_contact, fz_contact;  // the contact share, for the energy ledger
  std::vector<double> mass;  // ring mass per radian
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

// How an element failed (SPEC §1: whichever criterion comes first).
// How an element failed (SPEC §1): none for the conversion safeguards, else the criterion.
enum class FailureMode : std::uint8_t { none = 0, cockcroft_latham = 1, temperature = 2 };

struct ElementStore {
  std::vector<std::array<int, 4>> nodes;
  std::vector<int> part;
  std::vector<std::uint8_t> alive;  // 0 once converted to a particle
  std::vector<double> damage;  // Cockcroft–Latham omega
  // deviatoric stress, pressure, viscosity
  std::vector<double> s_rr, s_zz, s_tt, s_rz;
  std::vector<double> pressure, viscosity;
  // thermodynamic state
  std::vector<double> energy;  // internal energy per radian (J/rad)
  std::vector<double> plastic_strain, temperature;
  std::vector<double> mass;  // per radian, constant (Lagrangian)
  std::vector<double> volume0, volume;  // Int r dA: initial and current
  std::vector<double> sound_speed;  // from the EOS tangent, for viscosity, hourglass, dt

  int size() const { return static_cast<int>(nodes.size()); }
  void resize(int n) {
    nodes.assign(n, {0, 0, 0, 0});
    part.assign(n, 0);
    alive.assign(n, 1);
    for (auto* v : {&damage, &s_rr, &s_zz, &s_tt, &s_rz, &pressure, &viscosity, &energy, &plastic_strain, &temperature,
                    &mass, &volume0, &volume, &sound_speed})
      v->assign(n, 0.0);
  }
};

// Discrete particles made from failed elements (SPEC §1). Axisymmetric: each is a ring about the
// axis; mass per radian, like the nodes. They interact only through contact.
struct ParticleStore {
  std::vector<double> r, z, vr, vz, fr, fz;
  std::vector<double> mass;  // per radian (the element's full ring mass / 2 pi)
  std::vector<double> radius;  // contact radius of the ring's cross-section (grows to nominal)
  std::vector<double> nominal_radius;
  // The ring's smallest radius: where its section, at its element's density at conversion, just
  // reaches the axis, cbrt(m / (4 rho)) (sph_axis_radius). It turns there (advance_particles).
  std::vector<double> axis_radius;
  // The particle's own wave-transit time as a fraction of its element's: 1/n for the n x n
  // sub-particles of solver.particles_per_element, 1 for a whole element. Its springs use the
  // reference step dt_k times this (particle_contact.hpp), so a finer grain is as stiff as its size.
  std::vector<double> contact_time_scale;
  std::vector<double> energy;  // internal energy carried from the element (J per radian)
  std::vector<double> temperature;
  std::vector<int> part;  // origin part
  std::vector<FailureMode> mode;  // how its element failed
  std::vector<int> element;  // the element it came from

  int size() const { return static_cast<int>(r.size()); }
};

}  // namespace hvi
