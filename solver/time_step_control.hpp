#pragma once
// Time-step control (SPEC §1, §9): the next step is the smallest of every constraint — the
// stiffest element's CFL step, the solid contact's and the particle contact's closing-speed
// limits, the SPH particles' Courant step — guarded against NaN and collapse, and capped at twice the first step (the particle
// springs' stability bound, contact_forces.hpp). A pure reduction: it says which constraint won.
#include <limits>
#include <string>

#include "artificial_viscosity.hpp"
#include "state.hpp"

namespace hvi {

struct TimeStepParams {
  double cfl_safety = 0.6;  // solver.cfl_safety
  double dt_collapse_ratio = 0;  // solver.dt_collapse_ratio: below this fraction of the first step the run stops
};

enum class StepLimiter { element, solid_contact, particle_contact, sph_particles };
const char* describe(StepLimiter limiter);

struct StepConstraints {
  double element = 0;  // smallest stable element step, before the CFL safety factor
  double solid_contact = 0;  // PenaltyContact::time_step_limit
  double particle_contact = 0;  // ParticleContact::time_step_limit
  double sph_particles = std::numeric_limits<double>::infinity();  // SphCoupling::time_step_limit (none: DES)
};

struct StepChoice {
  double dt = 0;
  StepLimiter limited_by = StepLimiter::element;
  std::string error;  // not finite, or collapsed: the run stops
  bool ok() const { return error.empty(); }
};

StepChoice next_time_step(const StepConstraints& c, double dt_first, const TimeStepParams& params);

// The elements' stable step in the initial state (before the CFL safety factor).
double initial_element_time_step(const State& s, const ViscosityParams& viscosity);

}  // namespace hvi
