#include "run_3d.hpp"

#include <chrono>
#include <cmath>

#include "measurements_3d.hpp"
#include "scene_3d.hpp"
#include "simulation_3d.hpp"

namespace hvi {

namespace {
EnergyLedger ledger_of(const EnergyTally3& t) {
  return {t.kinetic, t.internal + t.particle_energy, t.hourglass_work, t.contact_work, t.eroded};
}
}  // namespace

RunResult run_3d(const Scene& scene, const RunOptions& options) {
  RunResult result;
  if (scene.classify.enabled) {
    result.status = RunStatus::error;
    result.stop_reason = StopReason::error;
    result.outcome = Outcome::error;
    result.error =
        "the 3D formulation does not classify outcomes yet (issue 15): set \"classify\": "
        "{\"enabled\": false} or run the scene axisymmetric";
    return result;
  }
  const auto start = std::chrono::steady_clock::now();
  const Scene3 s3 = scene_3d(scene);
  Simulation3 sim(s3, options.threads);
  result.elements = sim.state().elems.size();
  result.nodes = sim.state().nodes.size();
  sim.begin();
  result.initial_energy = ledger_of(sim.state().tally);
  bool cancelled = false;
  auto last_progress = std::chrono::steady_clock::now();
  while (sim.step()) {
    if (options.cancelled && options.cancelled()) {
      cancelled = true;
      break;
    }
    if (options.progress && std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(2)) {
      options.progress(sim.state().t - time_of_impact_3d(scene), s3.end_time - time_of_impact_3d(scene));
      last_progress = std::chrono::steady_clock::now();
    }
  }
  const RunResult3 r = sim.finish();
  const State3& s = sim.state();
  result.status = r.ok && !cancelled ? RunStatus::ok : RunStatus::error;
  result.error = cancelled ? "cancelled" : r.error;
  result.stop_reason = cancelled ? StopReason::cancelled : r.ok ? StopReason::end_time : StopReason::error;
  result.steps = r.steps;
  result.time = r.time;
  result.min_dt = r.min_dt;
  result.particles = r.particles;
  result.converted_elements = r.converted.elements;
  result.converted_by_distortion = r.converted.by_distortion;
  result.converted_folded = r.converted.folded;
  result.converted_crushed = r.converted.crushed;
  result.converted_small_step = r.converted.small_step;
  result.converted_no_sound_speed = r.converted.no_sound_speed;
  result.final_energy = ledger_of(s.tally);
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
        measure_3d(s, projectile, target, {v * std::sin(p.obliquity), 0.0, -v * std::cos(p.obliquity)});
    result.measurements.residual_velocity_pct = m.residual_velocity_pct;
    result.measurements.com_velocity_pct = m.com_velocity_pct;
    if (target >= 0) result.measurements.hole_diameter_mm = m.hole_diameter_mm;
    result.measurements.converted_pct = m.converted_pct;
  }
  if (scene.output.hdf5 || scene.output.pictures)
    result.warnings.push_back("the 3D formulation writes no fields or pictures yet (issue 15): none written");
  result.notes.push_back(std::string("3D formulation: ") +
                         (s3.constraints.size() == 2 ? "quarter model (symmetry planes x = 0, y = 0)"
                                                     : "half model (symmetry plane y = 0)") +
                         ", " + std::to_string(options.threads) + " thread(s)");
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hvi
