#include "sph_coupling.hpp"

#include <algorithm>

namespace hvi {

SphCoupling::SphCoupling(const std::vector<PartModel>& models, SphParams params)
    : materials_(models), params_(params) {}

void SphCoupling::copy_kinematics(State& s) const {
  const ParticleStore& P = s.particles;
  SphParticleStore& S = s.sph;
  S.r.assign(P.r.begin(), P.r.end());
  S.z.assign(P.z.begin(), P.z.end());
  S.vr.assign(P.vr.begin(), P.vr.end());
  S.vz.assign(P.vz.begin(), P.vz.end());
  S.mass.assign(P.mass.begin(), P.mass.end());
}

std::string SphCoupling::calc_sph_forces(State& s, double dt) {
  SphParticleStore& S = s.sph;
  const int n = S.size();
  fr_.assign(n, 0.0);
  fz_.assign(n, 0.0);
  if (n == 0) return {};
  axis_radius_.resize(n);
  for (int i = 0; i < n; ++i) axis_radius_[i] = sph_axis_radius(S.mass[i], S.density[i]);
  copy_kinematics(s);
  if (std::string error = calc_sph_accelerations(S, params_, work_); !error.empty()) return error;
  std::vector<double> axial_by_part(s.parts.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    fr_[i] = S.mass[i] * work_.ar[i];
    fz_[i] = S.mass[i] * work_.az[i];
    axial_by_part[S.part[i]] += fz_[i];
  }
  // The pair forces cancel over all particles; between parts they move momentum as a contact
  // between particles would, and the budget books them as such.
  for (std::size_t p = 0; p < s.parts.size(); ++p) s.parts[p].impulse.particle_particle += axial_by_part[p] * dt;
  return {};
}

std::string SphCoupling::update_sph_particles(State& s, double dt) {
  SphParticleStore& S = s.sph;
  const int n = S.size();
  if (n == 0) return {};
  // v^{n+1/2} from the kick (contact and SPH forces); the positions stay x^n for the half step.
  const ParticleStore& P = s.particles;
  S.vr.assign(P.vr.begin(), P.vr.end());
  S.vz.assign(P.vz.begin(), P.vz.end());
  const SphStep step = update_sph_material(S, materials_, params_, work_, dt);
  if (!step.error.empty()) return step.error;
  copy_kinematics(s);  // x^{n+1} (with the ParticleStore's axis mirror)
  s.tally.particle_energy = step.totals.internal;
  ParticleStore& Pw = s.particles;
  // An intact particle a criterion fractured now is fractured debris for the outcome too (a
  // spalled fragment must have fractured: classify.spall_needs_fracture).
  for (const SphStep::Fracture& f : step.fractures) Pw.mode[f.particle] = f.mode;
  s.converted.sph_fractured_later += static_cast<int>(step.fractures.size());
  std::copy(S.energy.begin(), S.energy.end(), Pw.energy.begin());
  std::copy(S.temperature.begin(), S.temperature.end(), Pw.temperature.begin());
  // The contact radius with the element faces: half the particle's spacing, sqrt(A) / 2 with A
  // its section now (h / smoothing factor is sqrt(A), sph_axisymmetric.cpp), as the conversion
  // set it for the element's sub-cell (conversion.cpp), so a compressed layer stays as close to
  // a face as a continuum's boundary would be (tests/test_sph_coupling.cpp: the interface).
  for (int i = 0; i < n; ++i) Pw.nominal_radius[i] = 0.5 * S.h[i] / params_.smoothing_factor;
  dt_limit_ = step.dt_next;
  return {};
}

void SphCoupling::add_sph_particles(State& s) {
  const int first = initialised_;
  if (s.sph.size() == first) return;
  initialised_ = s.sph.size();
  copy_kinematics(s);
  // Fractured: the element's deviatoric stress is released at conversion (its internal energy,
  // a scalar, is kept whole, so the ledger does not change), and a tension it held is gone.
  // Its section counts from the radius it has now (SphParticleStore::section_radius). An intact
  // particle keeps its element's stress and an unbounded section (sph_materials.hpp).
  SphParticleStore& S = s.sph;
  for (int i = first; i < S.size(); ++i)
    if (S.fractured[i]) mark_fractured(S, i, S.r[i]);
  const double dt_new = initialise_sph(s.sph, materials_, params_, work_, first);
  dt_limit_ = std::min(dt_limit_, dt_new);
}

}  // namespace hvi
