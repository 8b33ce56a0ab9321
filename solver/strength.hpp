#pragma once
// Modified Johnson–Cook von Mises plasticity with radial return (SPEC §1), as pure functions of a
// named local state. Used by the element update and by the material-point tests.
#include <algorithm>
#include <cmath>

#include "material.hpp"
#include "scene.hpp"

namespace hvi {

struct StrengthModel {
  StrengthKind kind = StrengthKind::mjc;
  double shear_modulus = 0;
  JohnsonCookParams jc;
  double t_ref = 293, t_melt = 893;
  double heating_factor = 0;  // chi / cp: dT = heating_factor * sigma_eq dp / rho

  static StrengthModel from(const Material& m, StrengthKind kind) {
    StrengthModel s;
    s.kind = kind;
    s.shear_modulus = m.shear_modulus();
    s.jc = m.strength;
    s.t_ref = m.room_temperature;
    s.t_melt = m.melting_temperature;
    s.heating_factor = m.specific_heat > 0 ? m.taylor_quinney / m.specific_heat : 0.0;
    return s;
  }
};

// Strain hardening part: sigma0 + Q1 (1 - exp(-C1 p)) + Q2 (1 - exp(-C2 p)), and its slope.
inline double mjc_hardening(const JohnsonCookParams& jc, double p) {
  return jc.yield_pa + jc.q1_pa * (1.0 - std::exp(-jc.c1 * p)) + jc.q2_pa * (1.0 - std::exp(-jc.c2 * p));
}
inline double mjc_hardening_slope(const JohnsonCookParams& jc, double p) {
  return jc.q1_pa * jc.c1 * std::exp(-jc.c1 * p) + jc.q2_pa * jc.c2 * std::exp(-jc.c2 * p);
}
// Thermal softening (1 - T*^m), T* = (T - T0)/(Tm - T0) clamped to [0, 1]: no strength at melt.
inline double mjc_thermal_factor(const StrengthModel& s, double temperature) {
  const double t_star = std::clamp((temperature - s.t_ref) / (s.t_melt - s.t_ref), 0.0, 1.0);
  return 1.0 - std::pow(t_star, s.jc.thermal_softening_m);
}
// Rate factor (1 + pdot/pdot0)^c, >= 1 for any pdot >= 0.
inline double mjc_rate_factor(const JohnsonCookParams& jc, double plastic_rate) {
  return std::pow(1.0 + std::max(plastic_rate, 0.0) / jc.reference_strain_rate, jc.rate_sensitivity);
}
inline double mjc_flow_stress(const StrengthModel& s, double p, double plastic_rate, double temperature) {
  return mjc_hardening(s.jc, p) * mjc_rate_factor(s.jc, plastic_rate) * mjc_thermal_factor(s, temperature);
}

// Deviatoric stress (axisymmetric: rr, zz, theta-theta, rz) and the plastic state it carries.
struct DeviatoricState {
  double s_rr = 0, s_zz = 0, s_tt = 0, s_rz = 0;
  double plastic_strain = 0;
  double temperature = 293;
};

// The same in 3D (issue 15): the six components of the symmetric deviator, Cartesian.
struct DeviatoricState3 {
  double s_xx = 0, s_yy = 0, s_zz = 0, s_xy = 0, s_yz = 0, s_zx = 0;
  double plastic_strain = 0;
  double temperature = 293;
};

inline double von_mises(double s_rr, double s_zz, double s_tt, double s_rz) {
  return std::sqrt(1.5 * (s_rr * s_rr + s_zz * s_zz + s_tt * s_tt + 2.0 * s_rz * s_rz));
}
inline double von_mises(const DeviatoricState& st) { return von_mises(st.s_rr, st.s_zz, st.s_tt, st.s_rz); }
inline double von_mises(const DeviatoricState3& st) {
  return std::sqrt(1.5 * (st.s_xx * st.s_xx + st.s_yy * st.s_yy + st.s_zz * st.s_zz +
                          2.0 * (st.s_xy * st.s_xy + st.s_yz * st.s_yz + st.s_zx * st.s_zx)));
}
// The radial return's scaling of the deviator onto the yield surface.
inline void scale_deviator(DeviatoricState& st, double f) {
  st.s_rr *= f;
  st.s_zz *= f;
  st.s_tt *= f;
  st.s_rz *= f;
}
inline void scale_deviator(DeviatoricState3& st, double f) {
  st.s_xx *= f;
  st.s_yy *= f;
  st.s_zz *= f;
  st.s_xy *= f;
  st.s_yz *= f;
  st.s_zx *= f;
}

// Radial return of a trial deviatoric stress (already rotated and incremented elastically).
// Solves sigma_trial - 3 G dp = sigma_y(p + dp, dp/dt, T) for dp by safeguarded Newton (the rate
// term's slope is huge at small dp, so bisection keeps the bracket). Temperature is that at the
// start of the step; adiabatic heating is added after the return. Returns dp. The same for the
// axisymmetric and the 3D deviator (DeviatoricState, DeviatoricState3): only its norm and its
// scaling depend on the layout.
template <class Deviator>
double radial_return(const StrengthModel& model, Deviator& st, double dt, double density) {
  if (model.kind == StrengthKind::elastic) return 0.0;
  const double trial = von_mises(st);
  const double thermal = mjc_thermal_factor(model, st.temperature);
  const double G3 = 3.0 * model.shear_modulus;
  if (trial <= mjc_hardening(model.jc, st.plastic_strain) * thermal) return 0.0;

  auto residual = [&](double dp, double& slope) {
    const double p = st.plastic_strain + dp;
    const double rate = dp / dt;
    const double h = mjc_hardening(model.jc, p);
    const double rf = mjc_rate_factor(model.jc, rate);
    const double base = 1.0 + rate / model.jc.reference_strain_rate;
    const double drf = model.jc.rate_sensitivity * rf / base / (model.jc.reference_strain_rate * dt);
    slope = -G3 - (mjc_hardening_slope(model.jc, p) * rf + h * drf) * thermal;
    return trial - G3 * dp - h * rf * thermal;
  };
  double lo = 0.0, hi = trial / G3;
  double dp = std::max(0.0, (trial - mjc_hardening(model.jc, st.plastic_strain) * thermal) / G3);
  for (int it = 0; it < 60; ++it) {
    double slope;
    const double g = residual(dp, slope);
    if (g > 0) lo = dp;
    else hi = dp;
    if (std::abs(g) <= 1e-12 * trial || hi - lo <= 1e-15 * (hi + 1e-300)) break;
    double next = dp - g / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    dp = next;
  }
  const double flow = trial - G3 * dp;  // equals sigma_y at convergence
  scale_deviator(st, flow / trial);
  st.plastic_strain += dp;
  st.temperature += model.heating_factor * flow * dp / density;
  return dp;
}

// One hypoelastic update of the deviatoric stress for rates D (deviatoric part taken here) and
// in-plane spin w = (dv_z/dr - dv_r/dz)/2, Jaumann objective rate (NUMERICS.md), then radial return.
// Returns dp.
inline double update_deviatoric_stress(const StrengthModel& model, DeviatoricState& st, double d_rr, double d_zz,
                                       double d_tt, double d_rz, double spin, double dt, double density) {
  // Jaumann rotation in the r–z plane by theta = spin dt; the hoop component does not rotate.
  // A rotation by theta turns (half-difference, shear) = ((s_rr - s_zz)/2, s_rz) by 2 theta; the
  // rational (Cayley) form of that turn is exactly orthogonal, so the rotation itself never changes
  // the stress magnitude, and agrees with the Jaumann increment to second order.
  const double t = spin * dt;
  const double cos2 = (1.0 - t * t) / (1.0 + t * t), sin2 = 2.0 * t / (1.0 + t * t);
  const double mean_rz = 0.5 * (st.s_rr + st.s_zz), half_diff = 0.5 * (st.s_rr - st.s_zz);
  const double rotated_diff = half_diff * cos2 - st.s_rz * sin2;
  st.s_rz = half_diff * sin2 + st.s_rz * cos2;
  st.s_rr = mean_rz + rotated_diff;
  st.s_zz = mean_rz - rotated_diff;
  const double mean = (d_rr + d_zz + d_tt) / 3.0;
  const double g2dt = 2.0 * model.shear_modulus * dt;
  st.s_rr += g2dt * (d_rr - mean);
  st.s_zz += g2dt * (d_zz - mean);
  st.s_tt += g2dt * (d_tt - mean);
  st.s_rz += g2dt * d_rz;
  return radial_return(model, st, dt, density);
}

}  // namespace hvi
