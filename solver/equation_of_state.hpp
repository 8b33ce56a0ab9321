#pragma once
// Equations of state (SPEC §1), pressure positive in compression. Both are linear in the internal
// energy, P = A(mu) + B(mu) E_v with E_v the internal energy per unit initial volume, which lets the
// energy equation be closed without iteration (NUMERICS.md "Strength and EOS updates").
#include <algorithm>
#include <cmath>

#include "material.hpp"
#include "scene.hpp"

namespace hvi {

struct EosModel {
  EosKind kind = EosKind::linear;
  double rho0 = 0;
  double bulk_modulus = 0;  // linear: P = K mu
  double rho0_c0_sq = 0;  // Mie–Grüneisen: rho0 c0^2
  double s = 0, gamma0 = 0, a = 0;
  // Spall strength (Pa): the tension the material sustains, p >= -tension_limit (0: unlimited).
  double tension_limit = 0;
  // Fractured material (SPH debris, issue 13): no tension at all, p >= 0.
  bool no_tension = false;

  static EosModel from(const Material& m, EosKind kind) {
    EosModel e;
    e.kind = kind;
    e.rho0 = m.density;
    e.bulk_modulus = m.bulk_modulus();
    e.rho0_c0_sq = m.density * m.mie_gruneisen.c0_m_s * m.mie_gruneisen.c0_m_s;
    e.s = m.mie_gruneisen.s;
    e.gamma0 = m.mie_gruneisen.gamma0;
    e.a = m.mie_gruneisen.a;
    e.tension_limit = m.spall_strength;
    return e;
  }

  // Largest compression the Steinberg denominator [1 - (s-1) mu] allows before it vanishes;
  // states beyond 90% of it are outside the fit and are refused by the solver.
  double max_compression() const { return kind == EosKind::mie_gruneisen && s > 1.0 ? 0.9 / (s - 1.0) : 1e30; }
};

// P = A(mu) + B(mu) * E_v, with the derivatives needed for the sound speed.
struct EosCoefficients {
  double A, B;  // pressure terms
  double dA, dB;  // d/dmu
};

inline EosCoefficients eos_coefficients(const EosModel& eos, double mu) {
  if (eos.kind == EosKind::linear) return {eos.bulk_modulus * mu, 0.0, eos.bulk_modulus, 0.0};
  const double B = eos.gamma0 + eos.a * mu;
  if (mu <= 0.0) return {eos.rho0_c0_sq * mu, B, eos.rho0_c0_sq, eos.a};
  // Compression: rho0 c0^2 mu [1 + (1 - Gamma0/2) mu - (a/2) mu^2] / [1 - (s-1) mu]^2
  const double num = mu * (1.0 + (1.0 - 0.5 * eos.gamma0) * mu - 0.5 * eos.a * mu * mu);
  const double dnum = 1.0 + 2.0 * (1.0 - 0.5 * eos.gamma0) * mu - 1.5 * eos.a * mu * mu;
  const double den = 1.0 - (eos.s - 1.0) * mu;
  const double A = eos.rho0_c0_sq * num / (den * den);
  const double dA = eos.rho0_c0_sq * (dnum / (den * den) + 2.0 * (eos.s - 1.0) * num / (den * den * den));
  return {A, B, dA, eos.a};
}

inline double eos_pressure(const EosModel& eos, double mu, double energy_per_initial_volume) {
  const EosCoefficients c = eos_coefficients(eos, mu);
  return c.A + c.B * energy_per_initial_volume;
}

// Isentropic bulk stiffness dP/dmu along dE_v = P dmu / (1+mu)^2 (energy follows -P dV).
inline double eos_bulk_stiffness(const EosModel& eos, double mu, double energy_per_initial_volume, double p) {
  const EosCoefficients c = eos_coefficients(eos, mu);
  const double k = c.dA + c.dB * energy_per_initial_volume + c.B * p / ((1.0 + mu) * (1.0 + mu));
  return k > 0.1 * c.dA ? k : 0.1 * c.dA;  // floor keeps the step estimate finite in odd states
}

// Grüneisen parameter Gamma(mu) = (Gamma0 + a mu) / (1 + mu) of the Steinberg form, whose thermal
// term (Gamma0 + a mu) E_v is rho Gamma e with E_v per initial volume; 0 for the linear EOS (no
// thermal pressure).
inline double eos_gruneisen(const EosModel& eos, double mu) {
  return eos.kind == EosKind::mie_gruneisen ? (eos.gamma0 + eos.a * mu) / (1.0 + mu) : 0.0;
}

// The compression mu at which the pressure vanishes for the internal energy E_v (per initial
// volume) on the expansion branch (mu <= 0): rho0 c0^2 mu + (Gamma0 + a mu) E_v = 0 for
// Mie–Grüneisen, mu = 0 for the linear EOS. Fractured material (no tension) expanded past it
// opens voids instead of thinning: its solid stays at this density (sph_axisymmetric.cpp).
inline double zero_pressure_compression(const EosModel& eos, double energy_per_initial_volume) {
  if (eos.kind == EosKind::linear) return 0.0;
  const double e = std::max(energy_per_initial_volume, 0.0);
  return -eos.gamma0 * e / (eos.rho0_c0_sq + eos.a * e);
}

// Energy-consistent pressure update over one step (trapezoidal p dV work):
//   E_new = E* - p_new dV / 2,  p_new = A + B E_new / V0   =>   p_new = (A + B E*/V0) / (1 + B dV / (2 V0))
// The tension is cut off at the spall strength, p_new >= -tension_limit (issue 12): past it the
// material opens (voids grow) at the tension it can carry instead of storing more; the work
// stays consistent, E_new = E* - p_new dV / 2 with the capped pressure, and the separation itself
// is the Cockcroft–Latham damage's to decide (it grows fastest under that tension).
// E_star: energy (per radian) after deviatoric and viscous work and the old half of the p dV work.
struct PressureUpdate {
  double pressure;
  double energy;
};

inline PressureUpdate update_pressure(const EosModel& eos, double mu, double E_star, double dV, double V0) {
  const EosCoefficients c = eos_coefficients(eos, mu);
  double p = (c.A + c.B * E_star / V0) / (1.0 + c.B * dV / (2.0 * V0));
  if (eos.tension_limit > 0.0 && p < -eos.tension_limit) p = -eos.tension_limit;
  if (eos.no_tension && p < 0.0) p = 0.0;
  return {p, E_star - 0.5 * p * dV};
}

}  // namespace hvi
