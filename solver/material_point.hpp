#pragma once
// The constitutive update of one material point over a step (pointwise physics: no mesh, no
// loop): deviatoric stress by radial return (strength.hpp), the deviatoric and viscous work, then
// pressure and energy to n+1 by the EOS (equation_of_state.hpp). Axisymmetric stress layout
// (rr, zz, theta-theta, rz) or the 3D one (xx, yy, zz, xy, yz, zx; issue 15).
#include <cmath>

#include "axisymmetric_quad.hpp"
#include "equation_of_state.hpp"
#include "part_model.hpp"
#include "strength.hpp"
#include "strength_3d.hpp"

namespace hvi {

// The temperature after the volume change of a step (issue 12; docs/studies/temperature_failure.md):
// the Mie–Grüneisen temperature equation c_v dT = T dS - c_v Gamma T dV / V, whose entropy comes
// from the plastic dissipation (strength.hpp adds chi sigma_eq dp / (rho c_p)) and from the shock,
// which the bulk viscosity carries: -q dV / m. Integrated over the step as
//   T_{n+1} = T* e^x + (-q dV) / (m c_v) (e^x - 1) / x,   x = -Gamma(mu_mid) dV / V_mid,
// with T* the temperature after the plastic heating and q the step's mean viscosity. Without the
// shock term the temperature saw only plastic work and no element of a 7 km/s impact ever reached
// Tc (isentropic compression heats, release cools; the shock's q work is its Rankine–Hugoniot
// entropy). mu at n+1, dv = V_{n+1} - V_n.
inline double shock_heated_temperature(const PartModel& model, double temperature, double mu, double q, double dv,
                                       double rho, double v0) {
  const double v_new = v0 / (1.0 + mu), v_old = v_new - dv;
  const double mu_mid = 0.5 * (mu + (v0 / v_old - 1.0));
  const double x = -eos_gruneisen(model.eos, mu_mid) * dv / (0.5 * (v_old + v_new));  // ln of the isentrope's factor
  double t = temperature * std::exp(x);
  if (q > 0.0 && dv < 0.0 && model.specific_heat > 0.0) {
    const double heat = -q * dv / (rho * v_new * model.specific_heat);
    // The heat enters along the step and is compressed with it: the exact solution of the linear
    // equation with the source constant over the step weighs it by (e^x - 1) / x.
    t += heat * (std::abs(x) > 1e-8 ? std::expm1(x) / x : 1.0 + 0.5 * x);
  }
  return t;
}

// A store's material point i (ElementStore or SphParticleStore: the same field names), read into
// and written back from the DeviatoricState the update works on.
template <class Store>
DeviatoricState deviatoric_state_of(const Store& store, int i) {
  return {store.s_rr[i], store.s_zz[i], store.s_tt[i], store.s_rz[i], store.plastic_strain[i], store.temperature[i]};
}
template <class Store>
void store_deviatoric_state(Store& store, int i, const DeviatoricState& st) {
  store.s_rr[i] = st.s_rr;
  store.s_zz[i] = st.s_zz;
  store.s_tt[i] = st.s_tt;
  store.s_rz[i] = st.s_rz;
  store.plastic_strain[i] = st.plastic_strain;
  store.temperature[i] = st.temperature;
}

struct MaterialPointUpdate {
  PressureUpdate eos;  // pressure and internal energy (per radian) at n+1
  double plastic_strain_increment;  // d eps_p over the step, for the damage increment
};

// The axisymmetric layout's stress step and deviatoric power (the 3D ones: strength_3d.hpp).
inline double update_deviatoric_stress(const StrengthModel& model, DeviatoricState& st, const RateOfDeformation& d,
                                       double dt, double density) {
  return update_deviatoric_stress(model, st, d.d_rr, d.d_zz, d.d_tt, d.d_rz, d.spin, dt, density);
}
inline double deviatoric_power(const DeviatoricState& s0, const DeviatoricState& s1, const RateOfDeformation& d) {
  return 0.5 * ((s0.s_rr + s1.s_rr) * d.d_rr + (s0.s_zz + s1.s_zz) * d.d_zz + (s0.s_tt + s1.s_tt) * d.d_tt +
                2.0 * (s0.s_rz + s1.s_rz) * d.d_rz);
}

// st: the deviatoric stress and plastic state, updated in place. energy, pressure: at n; q the
// bulk viscosity; dv the volume change over the step; volume_half the half-step volume (per
// radian; in 3D the volume) that carries the deviatoric work; mu = V0/V - 1 at n+1. One update
// for both formulations: the deviator's layout (DeviatoricState with RateOfDeformation, or
// DeviatoricState3 with RateOfDeformation3) only changes the stress step and the power.
template <class Deviator, class Rate>
MaterialPointUpdate update_material_point(const PartModel& model, Deviator& st, const Rate& d, double dt, double rho,
                                          double mu, double energy, double pressure, double q, double dv,
                                          double volume_half, double v0) {
  const Deviator s0 = st;
  const double plastic_strain_old = st.plastic_strain;
  update_deviatoric_stress(model.strength, st, d, dt, rho);
  // Deviatoric work with the mid-step stress (elastic and plastic), on the half-step volume.
  const double dev_power = deviatoric_power(s0, st, d);
  const double e_star = energy + volume_half * dev_power * dt - 0.5 * pressure * dv - q * dv;
  st.temperature = shock_heated_temperature(model, st.temperature, mu, q, dv, rho, v0);
  return {update_pressure(model.eos, mu, e_star, dv, v0), st.plastic_strain - plastic_strain_old};
}

}  // namespace hvi
