#pragma once
// Element failure (SPEC §1): Cockcroft–Latham damage or a critical temperature, whichever comes
// first. Pure functions of a material point's stress and history, shared by every formulation.
#include <algorithm>
#include <cmath>
#include <optional>

#include "part_model.hpp"
#include "stores.hpp"

namespace hvi {

// The largest principal stress of an axisymmetric stress state (Pa): the larger eigenvalue of the
// in-plane pair (sigma_rr, sigma_zz, sigma_rz), or the hoop stress sigma_tt, which is principal.
inline double largest_principal_stress(double srr, double szz, double stt, double srz) {
  const double centre = 0.5 * (srr + szz), half = 0.5 * (srr - szz);
  return std::max(centre + std::sqrt(half * half + srz * srz), stt);
}

// The largest principal stress of a 3D stress state (Pa): the largest eigenvalue of the symmetric
// tensor, by the trigonometric solution of its characteristic cubic (Smith, Commun. ACM 4, 168,
// 1961).
inline double largest_principal_stress(double sxx, double syy, double szz, double sxy, double syz, double szx) {
  const double off = sxy * sxy + syz * syz + szx * szx;
  const double q = (sxx + syy + szz) / 3.0;
  const double a = sxx - q, b = syy - q, c = szz - q;
  const double p2 = a * a + b * b + c * c + 2.0 * off;
  if (!(p2 > 0.0)) return q;  // isotropic
  const double p = std::sqrt(p2 / 6.0);
  // det((A - q I) / p) / 2, in [-1, 1] up to round-off
  const double det = a * (b * c - syz * syz) - sxy * (sxy * c - syz * szx) + szx * (sxy * syz - b * szx);
  const double r = std::clamp(det / (2.0 * p * p * p), -1.0, 1.0);
  return q + 2.0 * p * std::cos(std::acos(r) / 3.0);
}

// Cockcroft–Latham damage increment d omega = max(sigma_I, 0) d eps_p / Wc (0 while the largest
// principal stress is compressive).
inline double cockcroft_latham_increment(double sigma_1, double plastic_strain_increment, double wc) {
  return sigma_1 > 0.0 ? sigma_1 * plastic_strain_increment / wc : 0.0;
}

// The Cockcroft–Latham damage a material point takes over a step: its plastic strain increment
// dp under the largest principal stress of sigma = s - p I (0 without plastic flow, without a Wc,
// or under compression). The axisymmetric layout and the 3D one.
inline double cockcroft_latham_damage_step(const PartModel& model, const DeviatoricState& s, double pressure,
                                           double dp) {
  if (!(dp > 0.0 && model.cockcroft_latham_wc > 0.0)) return 0.0;
  const double s1 = largest_principal_stress(s.s_rr - pressure, s.s_zz - pressure, s.s_tt - pressure, s.s_rz);
  return cockcroft_latham_increment(s1, dp, model.cockcroft_latham_wc);
}
inline double cockcroft_latham_damage_step(const PartModel& model, const DeviatoricState3& s, double pressure,
                                           double dp) {
  if (!(dp > 0.0 && model.cockcroft_latham_wc > 0.0)) return 0.0;
  const double s1 =
      largest_principal_stress(s.s_xx - pressure, s.s_yy - pressure, s.s_zz - pressure, s.s_xy, s.s_yz, s.s_zx);
  return cockcroft_latham_increment(s1, dp, model.cockcroft_latham_wc);
}

// The critical temperature at density ratio eta = rho / rho0: melting rises with compression, and
// Tc = 0.9 Tm (SPEC §1) scales with it as the melt temperature does in the Steinberg–Cochran–Guinan
// (Lindemann) law, Tm(eta) = Tm0 exp(2a (1 - 1/eta)) eta^(2 (Gamma0 - a - 1/3)), with the
// equation of state's own Gamma0 and a (Steinberg, Cochran & Guinan, J. Appl. Phys. 51 (1980)
// 1498). A shocked element is far from molten at 3000 K under 90 GPa (the law gives 3.5 Tc there); it
// melts on release, and converting it then lets its particles keep the release's velocity instead
// of the shock's (docs/studies/temperature_failure.md). gamma0 = 0 (no Grüneisen EOS): Tc itself.
inline double critical_temperature_at(double tc, double eta, double gamma0, double a) {
  if (!(gamma0 > 0.0) || !(eta > 0.0)) return tc;
  return tc * std::exp(2.0 * a * (1.0 - 1.0 / eta)) * std::pow(eta, 2.0 * (gamma0 - a - 1.0 / 3.0));
}

// Which criterion fails the point now, if any: damage first, then temperature (SPEC §1). The
// damage is the one regularised over the part's material length (failure_check.hpp).
inline std::optional<FailureMode> failure_criterion(double damage, double temperature, double critical_temperature) {
  if (damage >= 1.0) return FailureMode::cockcroft_latham;
  if (temperature >= critical_temperature) return FailureMode::temperature;
  return std::nullopt;
}

// Whether a material point fails now, and how (SPEC §1): its regularised damage, its density
// ratio eta = V0 / V, temperature and pressure; the same for every formulation.
inline std::optional<FailureMode> material_point_failure(const PartModel& model, double damage, double eta,
                                                         double temperature, double pressure,
                                                         bool molten_once_released) {
  // The melt line only rises with compression (Tc(eta) >= Tc for eta >= 1): a compressed or
  // unstrained point below Tc and short of full damage cannot fail, and the exp/pow of
  // critical_temperature_at is left out of this per-point, per-step loop.
  if (damage < 1.0 && eta >= 1.0 && temperature < model.critical_temperature) return std::nullopt;
  const bool gruneisen = model.eos.kind == EosKind::mie_gruneisen;
  const double tc =
      critical_temperature_at(model.critical_temperature, eta, gruneisen ? model.eos.gamma0 : 0.0, model.eos.a);
  const auto mode = failure_criterion(damage, temperature, tc);
  // With solver.molten_conversion "released", a molten element still under pressure keeps that
  // pressure's work for its neighbours: a DES particle made of it now would fly off with the
  // velocity it has at the shock front and none of the release that spreads a debris cloud
  // (docs/solver.md "Molten elements convert once released").
  if (mode && *mode == FailureMode::temperature && molten_once_released && pressure > 0.0) return std::nullopt;
  return mode;
}

}  // namespace hvi
