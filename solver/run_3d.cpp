#include "run_3d.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "measurements_3d.hpp"
#include "outcome.hpp"
#include "printf_string.hpp"
#include "run_output_3d.hpp"
#include "scene_3d.hpp"
#include "section_svg.hpp"
#include "simulation_3d.hpp"

namespace hvi {

RunResult run_3d(const Scene& scene, const RunOptions& options) {
  RunResult result;
  const auto start = std::chrono::steady_clock::now();
  const Scene3 s3 = scene_3d(scene);
  Simulation3 sim(s3, options.threads);
  const double t_impact = time_of_impact_3d(scene);
  // SPEC §5 on the 3D state (outcome.hpp): the same criteria, masses of the whole body
  std::unique_ptr<OutcomeMonitor> outcome;
  if (scene.classify.enabled)
    outcome = std::make_unique<OutcomeMonitor>(scene, sim.state(), full_body_factor_3d(scene));
  std::optional<StopReason> decided;
  double next_check = 0;
  result.elements = sim.state().elems.size();
  result.nodes = sim.state().nodes.size();
  sim.begin();
  result.initial_energy = energy_ledger_3d(sim.state().tally);
  // Fields and pictures as in 2D (issue 15, item 5); the section is the plane of symmetry y = 0.
  RunOutput3 output(scene, options.output_dir, t_impact, full_body_factor_3d(scene) == 4.0);
  result.hdf5_path = output.open(sim.state());
  output.record_history_when_due(sim.state(), sim.dt());
  output.write_due_snapshots(sim.state());
  bool cancelled = false;
  auto last_progress = std::chrono::steady_clock::now();
  while (sim.step()) {
    output.record_history_when_due(sim.state(), sim.dt());
    output.write_due_snapshots(sim.state());
    if (options.cancelled && options.cancelled()) {
      cancelled = true;
      break;
    }
    if (outcome && sim.state().t >= next_check) {
      next_check = sim.state().t + scene.classify.check_interval;
      decided = outcome->check(sim.state(), t_impact);
      if (decided) break;  // early stop once the outcome is decided
    }
    if (options.progress && std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(2)) {
      options.progress(sim.state().t - t_impact, s3.end_time - t_impact);
      last_progress = std::chrono::steady_clock::now();
    }
  }
  const RunResult3 r = sim.finish();
  const State3& s = sim.state();
  result.status = r.ok && !cancelled ? RunStatus::ok : RunStatus::error;
  result.error = cancelled ? "cancelled" : r.error;
  result.stop_reason = cancelled ? StopReason::cancelled
                       : !r.ok   ? StopReason::error
                                 : decided.value_or(StopReason::end_time);
  if (outcome) {
    if (result.status == RunStatus::ok) {
      if (!decided) outcome->check(s, t_impact);  // the final state counts too
      result.outcome = outcome->outcome();
      result.evidence = outcome->evidence();
    } else {
      result.outcome = Outcome::error;  // an untrustworthy run is never a physical outcome (SPEC §5)
    }
  }
  result.steps = r.steps;
  result.time = r.time;
  result.min_dt = r.min_dt;
  record_step_tally(r.step_tally, result);
  result.particles = r.particles;
  result.converted_elements = r.converted.elements;
  result.converted_by_distortion = r.converted.by_distortion;
  result.converted_folded = r.converted.folded;
  result.converted_crushed = r.converted.crushed;
  result.converted_small_step = r.converted.small_step;
  result.converted_no_sound_speed = r.converted.no_sound_speed;
  result.final_energy = energy_ledger_3d(s.tally);
  result.momentum_budget = momentum_budget_3d(scene, s, full_body_factor_3d(scene));
  result.energy_error = r.energy_error;
  result.momentum_error =
      r.momentum0[2] != 0.0 ? std::abs(r.momentum[2] - r.momentum0[2]) / std::abs(r.momentum0[2]) : 0.0;
  result.final_dt = r.final_dt;
  result.hourglass_fraction =
      result.final_energy.internal > 0 ? result.final_energy.hourglass / result.final_energy.internal : 0.0;
  if (result.hourglass_fraction > 0.05)  // the axisymmetric run's warning
    result.warnings.push_back("hourglass energy is " + std::to_string(100 * result.hourglass_fraction).substr(0, 4) +
                              "% of internal energy");
  result.us_per_element_cycle = r.us_per_element_cycle;
  result.skipped_element_cycles_fraction = r.skipped_element_cycles_fraction;
  for (const auto& [part, t] : r.woken)
    result.notes.push_back(scene.parts[part].name +
                           printf_string(" dormant until t = %.3f us after impact", (t - t_impact) * 1e6));
  // The measurements of a projectile and its (first) plate.
  int projectile = -1, target = -1;
  for (int k = 0; k < static_cast<int>(scene.parts.size()); ++k) {
    if (scene.parts[k].shape == Shape::sphere && projectile < 0) projectile = k;
    if (scene.parts[k].shape == Shape::plate && target < 0) target = k;
  }
  if (result.status == RunStatus::ok && projectile >= 0) {
    const PartSpec& p = scene.parts[projectile];
    const double v = std::abs(p.velocity_z);
    const Measurements3 m =
        measure_3d(scene, s, projectile, target, {v * std::sin(p.obliquity), 0.0, -v * std::cos(p.obliquity)});
    result.measurements.residual_velocity_pct = m.residual_velocity_pct;
    result.measurements.com_velocity_pct = m.com_velocity_pct;
    if (target >= 0) result.measurements.hole_diameter_mm = m.hole_diameter_mm;
    result.measurements.converted_pct = m.converted_pct;
    result.measurements.front_velocity_pct = m.front_velocity_pct;
    result.measurements.cloud_diameter_mm = m.cloud_diameter_mm;
  }
  if (!options.final_picture_path.empty()) {
    try {
      const auto section = section_3d(scene, s, t_impact, full_body_factor_3d(scene) == 4.0);
      write_section_svg(section->view, options.final_picture_path);
    } catch (const std::exception& e) {
      result.warnings.push_back(std::string("final picture not written: ") + e.what());
    }
  }
  result.notes.push_back(std::string("3D formulation: ") +
                         (full_body_factor_3d(scene) == 4.0 ? "quarter model (symmetry planes x = 0, y = 0)"
                                                            : "half model (symmetry plane y = 0)") +
                         ", " + std::to_string(options.threads) + " thread(s)");
  // An unstable run keeps its last state for diagnosis; it is still never a result.
  output.history().push_back(history_sample_3d(s, sim.dt()));
  output.close(s, result.status != RunStatus::ok || output.snapshots_pending());
  result.history = std::move(output.history());
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hvi
