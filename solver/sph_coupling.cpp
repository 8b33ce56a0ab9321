#include "sph_coupling.hpp"

#include <algorithm>

namespace hvi {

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
  const SphStep step = update_sph_material(S, models_, params_, work_, dt);
  if (!step.error.empty()) return step.error;
  copy_kinematics(s);  // x^{n+1} (with the ParticleStore's axis mirror)
  s.tally.particle_energy = step.totals.internal;
  ParticleStore& Pw = s.particles;
  std::copy(S.energy.begin(), S.energy.end(), Pw.energy.begin());
  std::copy(S.temperature.begin(), S.temperature.end(), Pw.temperature.begin());
  dt_limit_ = step.dt_next;
  return {};
}

void SphCoupling::add_sph_particles(State& s, int first) {
  if (s.sph.size() == first) return;
  copy_kinematics(s);
  const double dt_new = initialise_sph(s.sph, models_, params_, work_, first);
  dt_limit_ = std::min(dt_limit_, dt_new);
}

}  // namespace hvi
