#pragma once
// Time-step control (SPEC §1, §9): the next step is the smallest of every constraint — the
// stiffest element's CFL step, the solid contact's and the particle contact's closing-speed
// limits, the SPH particles' Courant step — guarded against NaN and collapse, and capped at twice the first step (the particle
// springs' stability bound, contact_forces.hpp). A pure reduction: it says which constraint won.
#include <algorithm>
#include <array>
#include <limits>
#include <string>

#include "artificial_viscosity.hpp"
#include "state.hpp"

namespace hvi {

struct RunResult;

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
  double dt_elements = 0;  // the elements' own step (CFL safety and the 2 dt_first cap applied)
  StepLimiter limited_by = StepLimiter::element;
  std::string error;  // not finite, or collapsed: the run stops
  bool ok() const { return error.empty(); }
};

StepChoice next_time_step(const StepConstraints& c, double dt_first, const TimeStepParams& params);

// How far a run's steps fell below the elements' own step (issue 13 aims at 1.5x at most): what
// the contacts and the SPH particles cost in steps beyond the mesh's.
struct StepRatioTally {
  long steps = 0;
  long within_1_5 = 0;  // steps with dt_elements / dt <= 1.5
  double element_steps = 0;  // sum of dt / dt_elements: the steps the elements alone would need
  double worst = 1;  // the largest dt_elements / dt
  void add(const StepChoice& c) {
    const double ratio = c.dt_elements / c.dt;
    ++steps;
    if (ratio <= 1.5) ++within_1_5;
    element_steps += 1.0 / ratio;
    worst = std::max(worst, ratio);
  }
  // Steps taken over the steps the elements' CFL alone would have needed for the same time.
  double steps_ratio() const { return element_steps > 0 ? steps / element_steps : 1.0; }
  double fraction_within_1_5() const { return steps > 0 ? static_cast<double>(within_1_5) / steps : 1.0; }
};

// A run's record of its steps, the same in both formulations: which constraint set each
// (StepLimiter order: element, solid contact, particle contact, SPH), and the steps against the
// elements' own.
struct StepTally {
  std::array<long, 4> limited_by{};
  StepRatioTally ratio;
  void add(const StepChoice& c) {
    ++limited_by[static_cast<int>(c.limited_by)];
    ratio.add(c);
  }
};

// Copies the tally into the run's result (RunResult::steps_limited_by, the step_vs_element_cfl
// figures).
void record_step_tally(const StepTally& tally, RunResult& result);

// The elements' stable step in the initial state (before the CFL safety factor).
double initial_element_time_step(const State& s, const ViscosityParams& viscosity);

}  // namespace hvi
