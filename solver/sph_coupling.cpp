#include "sph_coupling.hpp"

#include <algorithm>

namespace hvi {

namespace {

// The material model of SPH debris (issue 13): every particle is an element that failed (by the
// Cockcroft–Latham or temperature criterion, or a distortion safeguard), so it is fractured
// material — it keeps its pressure in compression and carries neither tension nor shear (Benz &
// Asphaug, Icarus 107, 98, 1994: fully damaged material has no deviatoric stress and p >= 0). The
// EOS is cut at zero tension (EosModel::no_tension), the strength is gone (elastic with G = 0,
// so the deviator stays at the zero it starts from), and the sound speed is the bulk one.
std::vector<PartModel> fractured_debris_models(std::vector<PartModel> models) {
  for (PartModel& m : models) {
    m.eos.no_tension = true;
    m.strength.kind = StrengthKind::elastic;
    m.strength.shear_modulus = 0.0;
    m.shear_modulus = 0.0;
  }
  return models;
}

}  // namespace

SphCoupling::SphCoupling(const std::vector<PartModel>& models, SphParams params)
    : models_(fractured_debris_models(models)), params_(params) {}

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
  const SphStep step = update_sph_material(S, models_, params_, work_, dt);
  if (!step.error.empty()) return step.error;
  copy_kinematics(s);  // x^{n+1} (with the ParticleStore's axis mirror)
  s.tally.particle_energy = step.totals.internal;
  ParticleStore& Pw = s.particles;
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
  // Its section counts from the radius it has now (SphParticleStore::section_radius).
  SphParticleStore& S = s.sph;
  for (int i = first; i < S.size(); ++i) {
    S.s_rr[i] = S.s_zz[i] = S.s_tt[i] = S.s_rz[i] = 0.0;
    S.section_radius[i] = S.r[i];
  }
  const double dt_new = initialise_sph(s.sph, models_, params_, work_, first);
  dt_limit_ = std::min(dt_limit_, dt_new);
}

}  // namespace hvi
