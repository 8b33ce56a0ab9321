#include "run_result_json.hpp"

#include <cmath>
#include <optional>

#include "json_values.hpp"

namespace hvi {
namespace {

using nlohmann::json;

// A measurement the run did not make (or could not: non-finite) is null, never 0.
json measured(const std::optional<double>& x) { return value_or_null(x); }

json ledger(const EnergyLedger& e) {
  return {{"kinetic_j", finite_or_null(e.kinetic)},     {"internal_j", finite_or_null(e.internal)},
          {"hourglass_j", finite_or_null(e.hourglass)}, {"contact_j", finite_or_null(e.contact)},
          {"eroded_j", finite_or_null(e.eroded)},       {"total_j", finite_or_null(e.total())}};
}

}  // namespace

json to_json(const std::optional<OutcomeEvidence>& evidence) {
  if (!evidence) return nullptr;
  const OutcomeEvidence& e = *evidence;
  return {{"criterion", e.criterion},
          {"material", e.material},
          {"mass_g", finite_or_null(e.mass_g)},
          {"count", e.count},
          {"r_mm", finite_or_null(e.r_mm)},
          {"z_mm", finite_or_null(e.z_mm)},
          {"time_us", finite_or_null(e.time_us)},
          {"hole_diameter_mm", finite_or_null(e.hole_diameter_mm)}};
}

json to_json(const Measurements& m) {
  return {{"residual_velocity_pct", measured(m.residual_velocity_pct)},
          {"com_velocity_pct", measured(m.com_velocity_pct)},
          {"front_velocity_pct", measured(m.front_velocity_pct)},
          {"hole_diameter_mm", measured(m.hole_diameter_mm)},
          {"cloud_diameter_mm", measured(m.cloud_diameter_mm)},
          {"converted_pct", measured(m.converted_pct)},
          {"converted_by_temperature_pct", measured(m.converted_by_temperature_pct)}};
}

json to_json(const RunResult& result) {
  json j;
  j["status"] = to_string(result.status);
  if (result.status != RunStatus::ok) j["error"] = result.error;
  if (result.outcome != Outcome::none) {
    j["outcome"] = to_string(result.outcome);
    j["evidence"] = to_json(result.evidence);
  }
  j["measurements"] = to_json(result.measurements);
  j["energy_error"] = finite_or_null(result.energy_error);
  j["stop_reason"] = to_string(result.stop_reason);
  j["steps"] = result.steps;
  j["elements"] = result.elements;
  j["particles"] = result.particles;
  j["wall_s"] = finite_or_null(result.wall_s);

  j["nodes"] = result.nodes;
  j["converted_elements"] = result.converted_elements;
  j["converted_by_distortion"] = result.converted_by_distortion;
  j["converted_by_safeguard"] = {{"folded", result.converted_folded},
                                 {"crushed", result.converted_crushed},
                                 {"small_step", result.converted_small_step},
                                 {"no_sound_speed", result.converted_no_sound_speed}};
  j["sph_fractured_later"] = result.sph_fractured_later;
  j["time_us"] = finite_or_null(result.time * 1e6);
  j["final_dt_ns"] = finite_or_null(result.final_dt * 1e9);
  j["min_dt_ns"] = finite_or_null(result.min_dt * 1e9);
  j["steps_limited_by"] = {{"element", result.steps_limited_by[0]},
                           {"solid_contact", result.steps_limited_by[1]},
                           {"particle_contact", result.steps_limited_by[2]},
                           {"sph_particles", result.steps_limited_by[3]}};
  j["step_vs_element_cfl"] = {{"steps_ratio", finite_or_null(result.steps_over_element_cfl)},
                              {"fraction_within_1_5", finite_or_null(result.steps_within_1_5_element_cfl)},
                              {"worst", finite_or_null(result.worst_step_vs_element_cfl)}};
  j["momentum_error"] = finite_or_null(result.momentum_error);
  j["hourglass_fraction"] = finite_or_null(result.hourglass_fraction);
  j["us_per_element_cycle"] = finite_or_null(result.us_per_element_cycle);
  j["energy"] = {{"initial", ledger(result.initial_energy)}, {"final", ledger(result.final_energy)}};
  json budget = json::array();
  for (const PartMomentumBudget& b : result.momentum_budget)
    budget.push_back({{"part", b.part},
                      {"initial_n_s", finite_or_null(b.initial)},
                      {"final_n_s", finite_or_null(b.final)},
                      {"impulse_n_s",
                       {{"solid_contact", finite_or_null(b.solid_contact)},
                        {"particle_face", finite_or_null(b.particle_face)},
                        {"particle_particle", finite_or_null(b.particle_particle)}}},
                      {"unaccounted_n_s", finite_or_null(b.unaccounted())}});
  j["momentum_budget"] = budget;
  j["warnings"] = result.warnings;
  j["notes"] = result.notes;
  j["skipped_element_cycles_fraction"] = finite_or_null(result.skipped_element_cycles_fraction);
  j["hdf5"] = result.hdf5_path.empty() ? json(nullptr) : json(result.hdf5_path);
  return j;
}

}  // namespace hvi
