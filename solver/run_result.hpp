#pragma once
// What one run returns (SPEC §8 `hvi run --json`), and its time history.
#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hvi {

// How a run ended (SPEC §8 "status"): an error is never a physical result.
enum class RunStatus { ok, error };
// A shield run's classification (SPEC §5); none for a scene without classification.
enum class Outcome { none, perforation, spall, no_failure, error };
// Why the time loop stopped (SPEC §8 "stop_reason"); wall_time_bound: a study's wall-time bound cut
// the run short (study/study_run.hpp).
enum class StopReason { end_time, perforation, wall_settled, error, cancelled, wall_time_bound };

// The JSON words of SPEC §8 (Outcome::none is ""), and back: nullopt for any other text.
std::string_view to_string(RunStatus status);
std::string_view to_string(Outcome outcome);
std::string_view to_string(StopReason reason);
std::optional<RunStatus> parse_run_status(std::string_view text);
std::optional<Outcome> parse_outcome(std::string_view text);
std::optional<StopReason> parse_stop_reason(std::string_view text);
// For test and log messages.
std::ostream& operator<<(std::ostream& out, RunStatus status);
std::ostream& operator<<(std::ostream& out, Outcome outcome);
std::ostream& operator<<(std::ostream& out, StopReason reason);

// Energy ledger in joules of the full body of revolution (the solver sums per radian, x 2 pi).
struct EnergyLedger {
  double kinetic = 0;
  double internal = 0;  // EOS + deviatoric (elastic and plastic) + bulk-viscosity work
  double hourglass = 0;  // work dissipated by hourglass control
  double contact = 0;  // work absorbed by contact forces (penalty springs, particle contact)
  double eroded = 0;  // kinetic energy lost when failed elements became particles
  double total() const { return kinetic + internal + hourglass + contact + eroded; }
};

struct HistorySample {
  double time = 0;
  double dt = 0;
  EnergyLedger energy;
  double momentum_z = 0;  // axial momentum of the full body, true ring masses (kg m/s)
};

struct Measurements {
  // SPEC §4 as amended (issue 13): what the experiment measured, "the average velocity of the
  // centre disc in the debris cloud, where the majority of the projectile mass is located" — the
  // mass-weighted mean axial velocity of the leading half of the projectile's mass (all its
  // material, ordered by axial position from the front), % of impact.
  std::optional<double> residual_velocity_pct;
  // Axial velocity of the centre of mass of all projectile material, % of impact: what the
  // published simulations reported, compared with them.
  std::optional<double> com_velocity_pct;
  // Mean axial velocity of the leading projectile material (the particles ahead of the cloud
  // front that 98% of the projectile particle mass lies behind), % of impact: what a radiograph
  // sees move at the front of the projectile's debris. Not the SPEC §4 residual (docs/measurements.md).
  std::optional<double> front_velocity_pct;
  std::optional<double> hole_diameter_mm;
  std::optional<double> cloud_diameter_mm;
  std::optional<double> converted_pct;
  std::optional<double> converted_by_temperature_pct;
};

// Why a shield run was classified as it was (SPEC §5): which material crossed or detached, how
// much, where, when.
struct OutcomeEvidence {
  std::string criterion;  // e.g. "material passed the rear face", "hole through the wall"
  std::string material;  // part(s) of the material concerned
  double mass_g = 0;  // full-body mass concerned
  int count = 0;  // particles / element fragments concerned
  double r_mm = 0, z_mm = 0;  // a representative location (the farthest crossing / detachment)
  double time_us = 0;  // when it was first seen, after impact
  double hole_diameter_mm = 0;
};

// Where a part's axial momentum went (full body, kg m/s = N s, along +z; the projectile moves in
// -z): what it had, what it has, and the axial impulse the other parts gave it through each kind
// of contact. For a free part the three impulses account for the whole change, to round-off; for a
// plate held at its edge the rest ("unaccounted") is the reaction of the held nodes.
struct PartMomentumBudget {
  std::string part;
  double initial = 0, final = 0;
  double solid_contact = 0;  // node-to-surface contact between the parts' elements
  double particle_face = 0;  // particles against element faces
  double particle_particle = 0;  // particles against particles
  double unaccounted() const { return final - initial - solid_contact - particle_face - particle_particle; }
};

struct RunResult {
  RunStatus status = RunStatus::ok;
  std::string error;  // reason, when status is error
  StopReason stop_reason = StopReason::end_time;
  Outcome outcome = Outcome::none;  // shield scenes: perforation / spall / no_failure / error
  std::optional<OutcomeEvidence> evidence;
  long steps = 0;
  double time = 0;  // simulated time reached, s (from the start of the run)
  double final_dt = 0;
  double min_dt = 0;
  // Steps whose size each constraint set, in StepLimiter's order (time_step_control.hpp: element,
  // solid contact, particle contact, SPH particles): what the run's steps went to.
  std::array<long, 4> steps_limited_by{};
  // The steps against the elements' own CFL step (time_step_control.hpp StepRatioTally): steps
  // taken over those the elements alone would need, the fraction within 1.5x of it, the worst.
  double steps_over_element_cfl = 1, steps_within_1_5_element_cfl = 1, worst_step_vs_element_cfl = 1;
  int elements = 0;
  int nodes = 0;
  int particles = 0;
  int converted_elements = 0;
  int converted_by_distortion = 0;  // elements converted because they folded, not by a failure criterion
  // converted_by_distortion by the safeguard that fired (issue 6): a folded corner; a crush of more
  // than a quarter of the volume in one step; an own step below solver.erosion_dt_ratio of the
  // first; no real sound speed (EOS tangent negative).
  int converted_folded = 0, converted_crushed = 0, converted_small_step = 0, converted_no_sound_speed = 0;
  // SPH only: particles a safeguard made intact (strength kept, sph_materials.hpp) that a failure
  // criterion fractured later.
  int sph_fractured_later = 0;
  EnergyLedger initial_energy, final_energy;
  double energy_error = 0;  // |E_total - E_total(0)| / E_total(0)
  double momentum_error = 0;  // |P_z - P_z(0)| / |P_z(0)| (external reactions excluded: see solver)
  double hourglass_fraction = 0;  // hourglass work / internal energy at the end
  double wall_s = 0;
  double us_per_element_cycle = 0;
  Measurements measurements;
  std::vector<PartMomentumBudget> momentum_budget;  // one per part, in scene order
  std::vector<std::string> warnings;
  std::vector<std::string> notes;  // what the run left out and when (dormant parts)
  double skipped_element_cycles_fraction = 0;  // element updates left out (dormant parts) / all
  std::string hdf5_path;
  std::vector<HistorySample> history;
};

}  // namespace hvi
