#pragma once
// Element failure (SPEC §1): Cockcroft–Latham damage, the spall (tensile pressure) limit or a
// critical temperature, whichever comes first. Pure functions of a material point's stress and history, shared by every formulation.
#include <algorithm>
#include <cmath>
#include <optional>

#include "stores.hpp"

namespace hvi {

// The largest principal stress of an axisymmetric stress state (Pa): the larger eigenvalue of the
// in-plane pair (sigma_rr, sigma_zz, sigma_rz), or the hoop stress sigma_tt, which is principal.
inline double largest_principal_stress(double srr, double szz, double stt, double srz) {
  const double centre = 0.5 * (srr + szz), half = 0.5 * (srr - szz);
  return std::max(centre + std::sqrt(half * half + srz * srz), stt);
}

// Cockcroft–Latham damage increment d omega = max(sigma_I, 0) d eps_p / Wc (0 while the largest
// principal stress is compressive).
inline double cockcroft_latham_increment(double sigma_1, double plastic_strain_increment, double wc) {
  return sigma_1 > 0.0 ? sigma_1 * plastic_strain_increment / wc : 0.0;
}

// The failure criteria read at a material point (SPEC §1), each already regularised over the
// material length where the part has one (failure_check.hpp).
struct FailureInputs {
  double damage = 0;  // Cockcroft–Latham omega
  double pressure = 0;  // Pa, positive in compression
  double temperature = 0;  // K
};

struct FailureLimits {
  double critical_temperature = 0;  // Tc, K
  double spall_strength = 0;  // Pa; 0: no tensile limit
};

// Which criterion fails the point now, if any: damage first, then the tensile (spall) limit of the
// equation of state, then temperature.
inline std::optional<FailureMode> failure_criterion(const FailureInputs& in, const FailureLimits& limits) {
  if (in.damage >= 1.0) return FailureMode::cockcroft_latham;
  if (limits.spall_strength > 0.0 && in.pressure <= -limits.spall_strength) return FailureMode::spall;
  if (in.temperature >= limits.critical_temperature) return FailureMode::temperature;
  return std::nullopt;
}

}  // namespace hvi
