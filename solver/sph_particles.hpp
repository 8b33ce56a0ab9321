#pragma once
// SPH particles (issue 13): rings about the axis, like the discrete particles of stores.hpp, that
// keep the stress, internal energy and material model of the element they came from and interact
// as a continuum (sph_axisymmetric.hpp). Structure-of-arrays with the ParticleStore's conventions
// (mass and energy per radian, SI), so a later slice can merge the two stores.
#include <cstdint>
#include <vector>

namespace hvi {

struct SphParticleStore {
  std::vector<double> r, z;  // position x^n
  std::vector<double> vr, vz;  // velocity v^{n-1/2}, then v^{n+1/2} after the step
  std::vector<double> mass;  // per radian (the ring's mass / 2 pi), constant
  std::vector<double> density;  // true density rho (kg/m^3), by the continuity equation
  std::vector<double> h;  // smoothing length, from the area m / (rho r) (sph_axisymmetric.hpp)
  // The largest radius at which the ring's section m / (rho r) sets its smoothing length. Fractured
  // debris: its radius at conversion — a fractured ring stretched round the hoop breaks into
  // fragments that keep their own size instead of thinning as 1/r, so h does not shrink (nor the
  // time step with it) as the cloud expands. Intact material (0 on entry): unbounded.
  std::vector<double> section_radius;
  std::vector<double> pressure;
  std::vector<double> s_rr, s_zz, s_tt, s_rz;  // deviatoric stress
  std::vector<double> plastic_strain, temperature;
  // Cockcroft–Latham omega: the element's, regularised over the material length as its failure
  // check read it (failure_check.hpp), then the particle's own increments (sph_axisymmetric.cpp).
  std::vector<double> damage;
  std::vector<double> energy;  // internal energy per radian (J/rad)
  std::vector<double> sound_speed;  // from the EOS tangent, for the viscosity and the time step
  // Balsara's shear factor f of the viscosity, in [0, 1], from the velocity gradient of the last
  // step (sph_axisymmetric.hpp SphParams::shear_limiter); 1 for a particle not stepped yet.
  std::vector<double> viscosity_factor;
  std::vector<int> part;  // origin part: indexes the PartModel list
  // 1: fractured material (no strength, no tension); 0: intact, with its part's own models until
  // a failure criterion fractures it (sph_materials.hpp).
  std::vector<std::uint8_t> fractured;

  int size() const { return static_cast<int>(r.size()); }
  void resize(int n) {
    for (auto* v : {&r, &z, &vr, &vz, &mass, &density, &h, &section_radius, &pressure, &s_rr, &s_zz, &s_tt, &s_rz,
                    &plastic_strain, &temperature, &damage, &energy, &sound_speed})
      v->assign(n, 0.0);
    viscosity_factor.assign(n, 1.0);
    part.assign(n, 0);
    fractured.assign(n, 0);
  }
};

// A particle becomes fractured debris (at conversion or when a criterion fractures an intact
// one): its deviator is released (the internal energy, a scalar, is kept whole, so the ledger does
// not change) and its section counts from its radius now (section_radius above).
inline void mark_fractured(SphParticleStore& P, int i, double radius) {
  P.fractured[i] = 1;
  P.s_rr[i] = P.s_zz[i] = P.s_tt[i] = P.s_rz[i] = 0.0;
  P.section_radius[i] = radius;
}

}  // namespace hvi
