#include "simulation.hpp"

#include <algorithm>
#include <cmath>

#include "contact_forces.hpp"
#include "energy_ledger.hpp"
#include "initial_state.hpp"
#include "measurements.hpp"
#include "nodal_update.hpp"
#include "printf_string.hpp"
#include "run_3d.hpp"
#include "section_svg.hpp"

namespace hvi {

namespace {

ElementUpdateParams element_update_params(const Scene& scene) {
  ElementUpdateParams p;
  p.models = part_models(scene);
  for (const auto& part : scene.parts) p.part_names.push_back(part.name);
  p.viscosity.quadratic = scene.solver.bulk_viscosity_quadratic;
  p.viscosity.linear = scene.solver.bulk_viscosity_linear;
  p.failure = scene.solver.failure;
  return p;  // erosion_dt: set by begin(), from the first step
}
}  // namespace

Simulation::Simulation(const Scene& scene, const RunOptions& options)
    : scene_(scene),
      options_(options),
      hourglass_{scene.solver.hourglass_coefficient},
      element_update_(element_update_params(scene)),
      conversion_(ConversionParams::from(scene.solver)),
      time_step_{scene.solver.cfl_safety, scene.solver.dt_collapse_ratio},
      energy_guard_{scene.solver.energy_error_limit, scene.solver.contact_penalty, scene.solver.particle_penalty,
                    scene.solver.cfl_safety},
      state_(initial_state(scene, element_update_.models)),
      failure_check_(state_, element_update_.models, scene.solver.molten_conversion == MoltenConversion::released),
      output_(scene, options.output_dir) {
  if (scene.solver.particle_kind == ParticleKind::sph) {
    SphParams sph_params;
    sph_params.shear_limiter = scene.solver.sph_shear_limiter;
    sph_ = std::make_unique<SphCoupling>(element_update_.models, sph_params);
  }
  result_.elements = state_.elems.size();
  result_.nodes = state_.nodes.size();
}

void Simulation::begin() {
  wall_start_ = Clock::now();
  State& s = state_;
  // Time origin: SPEC §3 measures from first contact; the projectile starts `gap` above the target.
  if (scene_.time.relative_to_impact) {
    const PartSpec& projectile = scene_.parts.front();
    s.t_impact = scene_.projectile_gap / std::hypot(projectile.velocity_r, projectile.velocity_z);
  }
  t_end_ = s.t_impact + scene_.time.end;
  result_.hdf5_path = output_.open(s);

  double ke = 0, pz = 0;
  for (PartRecord& p : s.parts) p.impulse = PartImpulse{};
  for (int n = 0; n < s.nodes.size(); ++n) {
    ke += s.nodes.mass[n] * (s.nodes.vr[n] * s.nodes.vr[n] + s.nodes.vz[n] * s.nodes.vz[n]);
    pz += s.nodes.mass[n] * s.nodes.vz[n];
    s.parts[s.nodes.part[n]].impulse.initial += s.nodes.mass[n] * s.nodes.vz[n];
  }
  const ParticleStore& P = s.particles;  // elements converted before the run began (tests)
  for (int i = 0; i < P.size(); ++i) {
    ke += P.mass[i] * (P.vr[i] * P.vr[i] + P.vz[i] * P.vz[i]);
    pz += P.mass[i] * P.vz[i];
    s.parts[P.part[i]].impulse.initial += P.mass[i] * P.vz[i];
  }
  s.tally.kinetic = 0.5 * ke;
  s.tally.momentum_z = pz;
  result_.initial_energy = energy_ledger(s);
  if (scene_.classify.enabled) outcome_ = std::make_unique<OutcomeMonitor>(scene_, s);
  energy0_ = result_.initial_energy.total();
  momentum0_ = axial_momentum(s);

  const double dt_elements = initial_element_time_step(s, element_update_.viscosity);
  dt_ = std::min(time_step_.cfl_safety * dt_elements,
                 s.solid_contact->time_step_limit(s.nodes, scene_.solver.contact_closing_fraction));
  if (sph_) {  // elements converted before the run began (tests): SPH particles from the start
    sph_->add_sph_particles(s);
    dt_ = std::min(dt_, sph_->time_step_limit());
  }
  dt_first_ = min_dt_ = dt_;
  s.dormant.init(scene_.solver.dormant_parts, s.nodes, static_cast<int>(scene_.parts.size()));
  wake_dormant_parts();  // a part already within reach (the target under a projectile 0.05 mm away)
  element_update_.erosion_dt = scene_.solver.erosion_dt_ratio * dt_elements;
  output_.record_history(s, dt_);
  output_.write_due_snapshots(s);
  last_progress_ = loop_start_ = Clock::now();
}

void Simulation::wake_dormant_parts() {
  State& s = state_;
  if (!s.dormant.any()) return;
  for (int p : s.dormant.wake(s.nodes, s.particles, dt_first_, coarsest_plate_mesh_size(scene_)))
    // Its elements join this step's update (at rest: unchanged) and so the next step's size.
    result_.notes.push_back(scene_.parts[p].name +
                            printf_string(" dormant until t = %.3f us after impact", (s.t - s.t_impact) * 1e6));
}

bool Simulation::stop(std::string reason) {
  result_.status = RunStatus::error;
  result_.error = std::move(reason);
  return false;
}

// One cycle (LULESH's LagrangeLeapFrog): forces, nodes, elements, conversion, then the next
// step's size and the guards. Returns false when the run has ended (end time reached, outcome
// decided, or an error).
bool Simulation::step() {
  State& s = state_;
  if (result_.status != RunStatus::ok || early_stop_ || s.t >= t_end_ * (1.0 - 1e-12)) return false;
  const double dt = std::min(dt_, t_end_ - s.t);

  calc_forces_for_elems(s, hourglass_);
  calc_contact_forces(s, dt, dt_first_);
  if (sph_) {
    // SPH particles: their pair forces at the same x^n join the contact forces in one kick, and
    // their material update follows on the new geometry (sph_coupling.hpp).
    if (std::string error = sph_->calc_sph_forces(s, dt); !error.empty()) return stop(error);
    advance_nodes(s, dt);
    advance_particles(s, dt, {sph_->force_r(), sph_->force_z(), sph_->axis_radius()});
    if (std::string error = sph_->update_sph_particles(s, dt); !error.empty()) return stop(error);
  } else {
    advance_nodes(s, dt);
    advance_particles(s, dt);
  }
  s.t += dt;
  ++steps_;
  wake_dormant_parts();
  const ElementUpdate update = update_elems(s, element_update_, dt, failed_);
  if (!update.ok()) return stop(update.error);
  if (element_update_.failure) failure_check_.run(s, failed_);
  convert_failed_elements(s, conversion_, failed_);
  if (sph_) sph_->add_sph_particles(s);

  StepConstraints constraints{update.dt_min,
                              s.solid_contact->time_step_limit(s.nodes, scene_.solver.contact_closing_fraction),
                              s.particle_contact->time_step_limit()};
  if (sph_) constraints.sph_particles = sph_->time_step_limit();
  const StepChoice next = next_time_step(constraints, dt_first_, time_step_);
  if (!next.ok()) return stop(next.error);
  step_tally_.add(next);
  dt_ = next.dt;
  min_dt_ = std::min(min_dt_, dt_);
  // A run whose ledger stops balancing is stopped, never reported.
  if (std::string reason = check_energy(energy_ledger(s), energy0_, energy_guard_); !reason.empty())
    return stop(std::move(reason));

  output_.record_history_when_due(s, dt_);
  output_.write_due_snapshots(s);
  if (steps_ >= scene_.solver.max_steps) return stop("reached solver.max_steps");
  if (outcome_ && s.t >= next_outcome_check_) {
    next_outcome_check_ = s.t + scene_.classify.check_interval;
    early_stop_ = outcome_->check(s);
    if (early_stop_) return false;
  }
  if (options_.cancelled && options_.cancelled()) {
    cancelled_ = true;
    return stop("cancelled");
  }
  report_progress();
  return true;
}

void Simulation::report_progress() {
  if (options_.progress && Clock::now() - last_progress_ > std::chrono::seconds(2)) {
    options_.progress(state_.t - state_.t_impact, t_end_ - state_.t_impact);
    last_progress_ = Clock::now();
  }
}

RunResult Simulation::finish() {
  const State& s = state_;
  const double loop_s = std::chrono::duration<double>(Clock::now() - loop_start_).count();
  result_.stop_reason = cancelled_                        ? StopReason::cancelled
                        : result_.status != RunStatus::ok ? StopReason::error
                                                          : early_stop_.value_or(StopReason::end_time);
  if (outcome_) {
    if (result_.status == RunStatus::ok) {
      if (!early_stop_) outcome_->check(s);  // the final state counts too
      result_.outcome = outcome_->outcome();
      result_.evidence = outcome_->evidence();
    } else {
      result_.outcome = Outcome::error;  // an untrustworthy run is never a physical outcome (SPEC §5)
    }
  }
  output_.record_history(s, dt_);
  result_.steps = steps_;
  result_.particles = s.particles.size();
  result_.converted_elements = s.converted.elements;
  result_.converted_by_distortion = s.converted.by_distortion;
  result_.converted_folded = s.converted.folded;
  result_.converted_crushed = s.converted.crushed;
  result_.converted_small_step = s.converted.small_step;
  result_.converted_no_sound_speed = s.converted.no_sound_speed;
  result_.sph_fractured_later = s.converted.sph_fractured_later;
  result_.time = s.t;
  result_.final_dt = dt_;
  result_.min_dt = min_dt_;
  record_step_tally(step_tally_, result_);
  result_.final_energy = energy_ledger(s);
  const double scale = energy0_ > 0 ? energy0_ : 1.0;
  result_.energy_error = std::abs(result_.final_energy.total() - energy0_) / scale;
  const double pz = axial_momentum(s);
  result_.momentum_error = momentum0_ != 0.0 ? std::abs(pz - momentum0_) / std::abs(momentum0_) : std::abs(pz);
  result_.hourglass_fraction =
      result_.final_energy.internal > 0 ? result_.final_energy.hourglass / result_.final_energy.internal : 0.0;
  if (result_.hourglass_fraction > 0.05)
    result_.warnings.push_back(
        printf_string("hourglass energy is %.1f%% of internal energy", 100 * result_.hourglass_fraction));
  const double all_cycles = s.skipped_element_cycles + s.element_cycles;
  result_.skipped_element_cycles_fraction = all_cycles > 0 ? s.skipped_element_cycles / all_cycles : 0.0;
  result_.us_per_element_cycle =
      steps_ > 0 && s.elems.size() > 0 ? 1e6 * loop_s / (double(steps_) * s.elems.size()) : 0;
  if (result_.status == RunStatus::ok) result_.measurements = measure(scene_, s);
  result_.momentum_budget = momentum_budget(scene_, s);
  if (!options_.final_picture_path.empty()) {
    try {
      write_section_svg(section_view(scene_, s), options_.final_picture_path);
    } catch (const std::exception& e) {
      result_.warnings.push_back(std::string("final picture not written: ") + e.what());
    }
  }
  // An unstable run keeps its last state for diagnosis; it is still never a result.
  output_.close(s, result_.status != RunStatus::ok || output_.snapshots_pending());
  result_.history = std::move(output_.history());
  result_.wall_s = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  return result_;
}

RunResult Simulation::run() {
  begin();
  while (step()) {}
  return finish();
}

RunResult run(const Scene& scene, const RunOptions& options) {
  try {
    if (scene.formulation == Formulation::three_d) return run_3d(scene, options);
    Simulation sim(scene, options);
    return sim.run();
  } catch (const std::exception& ex) {
    RunResult r;
    r.status = RunStatus::error;
    r.error = ex.what();
    r.stop_reason = StopReason::error;
    return r;
  }
}

}  // namespace hvi
