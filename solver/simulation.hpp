#pragma once
// The explicit Lagrangian time loop for the axisymmetric formulation (STYLE.md: LULESH's cycle).
// Central differences: forces at x^n from the stress at n; velocities to n+1/2; positions to n+1;
// then the elements' rates on the half-step geometry, stress, EOS and energy to n+1, and the next
// stable step. Each phase is a function over the State in a file of its own; step() lists them.
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "conversion.hpp"
#include "element_forces.hpp"
#include "element_update.hpp"
#include "failure_check.hpp"
#include "guards.hpp"
#include "outcome.hpp"
#include "run_output.hpp"
#include "run_result.hpp"
#include "scene.hpp"
#include "solver.hpp"
#include "sph_coupling.hpp"
#include "state.hpp"
#include "time_step_control.hpp"

namespace hvi {

class Simulation {
 public:
  Simulation(const Scene& scene, const RunOptions& options);
  RunResult run();  // begin(); while (step()); finish()

  // The same, one cycle at a time (a caller may look at, or change, the state between cycles).
  void begin();
  bool step();
  RunResult finish();

  const Scene& scene() const { return scene_; }
  const State& state() const { return state_; }
  State& state() { return state_; }

 private:
  bool stop(std::string reason);  // status error with the reason; returns false (the loop ends)
  void wake_dormant_parts();
  void report_progress();

  const Scene& scene_;
  RunOptions options_;
  // Each phase's parameters, from the scene's solver settings.
  HourglassParams hourglass_;
  ElementUpdateParams element_update_;
  ConversionParams conversion_;
  TimeStepParams time_step_;
  EnergyGuardParams energy_guard_;

  State state_;
  std::unique_ptr<SphCoupling> sph_;  // solver.particle_kind "sph" only
  FailureCheck failure_check_;  // the failure criteria over each part's material length
  FailedElements failed_;  // elements that failed this step, converted after the update
  RunOutput output_;
  std::unique_ptr<OutcomeMonitor> outcome_;  // shield scenes only
  double next_outcome_check_ = 0;
  std::optional<StopReason> early_stop_;  // why the run stopped before its end time (outcome decided)
  bool cancelled_ = false;  // RunOptions::cancelled said stop
  RunResult result_;

  // time loop
  using Clock = std::chrono::steady_clock;
  Clock::time_point wall_start_, loop_start_, last_progress_;
  double t_end_ = 0, dt_ = 0, dt_first_ = 0, min_dt_ = 0;
  StepTally step_tally_;  // which constraint set each step, and the steps against the elements' own
  double energy0_ = 0, momentum0_ = 0;
  long steps_ = 0;
};

}  // namespace hvi
