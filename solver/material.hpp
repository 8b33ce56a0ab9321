#pragma once
// Material data as read from configs/materials/*.json (SPEC §2). SI units inside the solver.
#include <string>

namespace hvi {

// Modified Johnson–Cook flow stress parameters (SPEC §1):
// sigma_eq = (sigma0 + Q1(1-exp(-C1 p)) + Q2(1-exp(-C2 p))) (1 + pdot/pdot0)^c (1 - T*^m)
struct JohnsonCookParams {
  double yield_pa = 0;  // sigma0
  double q1_pa = 0, c1 = 0;  // first Voce term
  double q2_pa = 0, c2 = 0;  // second Voce term
  double rate_sensitivity = 0;  // c
  double reference_strain_rate = 1;  // pdot0, 1/s
  double thermal_softening_m = 1;  // m
};

// Mie–Grüneisen, Steinberg form with one s-term and first-order volume correction a.
struct MieGruneisenParams {
  double c0_m_s = 0;
  double s = 0;
  double gamma0 = 0;
  double a = 0;
};

struct Material {
  std::string name;
  double density = 0;  // rho0, kg/m^3
  double youngs_modulus = 0;  // E, Pa
  double poisson_ratio = 0;  // nu
  double specific_heat = 0;  // cp, J/(kg K)
  double taylor_quinney = 0.9;  // chi: fraction of plastic work turned into heat
  double room_temperature = 293;  // T0, K
  double melting_temperature = 0;  // Tm, K
  double critical_temperature = 0;  // Tc, K (failure by temperature, issue 3)
  double thermal_expansion = 0;  // alpha, 1/K (carried for completeness; no thermal strain model)
  double cockcroft_latham_wc = 0;  // Wc, Pa (failure, issue 3)
  // Spall strength, Pa: the equation of state's tension cutoff, p >= -spall_strength (issue 12).
  // 0: no tensile limit.
  double spall_strength = 0;
  // Material length, m, over which the damage is averaged before the failure criterion reads it (non-local regularisation, issue 12; docs/solver.md). 0: local.
  double regularisation_length = 0;
  JohnsonCookParams strength;
  MieGruneisenParams mie_gruneisen;

  double bulk_modulus() const { return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio)); }
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

}  // namespace hvi
