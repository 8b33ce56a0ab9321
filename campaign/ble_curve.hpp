#pragma once
// A campaign's ballistic limit curve as read from the store (issue 4, item 6): per velocity the
// simulated bracket and d_c, the empirical d_c beside it, the anomalies the search met, and the
// runs behind the answer with their cost and energy error. Built once; the `hvi ble --json`
// document, the table and the SVG (ble_report.hpp), the server's endpoint and its page all render
// from it, so they show the same numbers.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "failure_transition.hpp"
#include "run_result.hpp"
#include "run_store.hpp"

namespace hvi {

// Something the search met that a reader should know (non-monotonic outcomes in d, no bracket...).
struct BleAnomaly {
  std::string kind;
  std::optional<double> diameter_mm;  // where it was seen, when it was seen at one diameter
  std::string message;
};

// One bisection step: the run behind it, its verdict and its cost.
struct BleEvaluation {
  int sequence = 0;
  double diameter_mm = 0;
  std::int64_t run_id = 0;
  RunStatus status = RunStatus::error;
  Outcome outcome = Outcome::none;  // none when the run has none
  std::optional<StopReason> stop_reason;  // none when the stored document has none
  double energy_error = 0;
  double wall_s = 0;
  std::string error;  // "" when none
};

// One bracket end rerun at the next finer shield mesh (the mesh check, campaign_runner.hpp).
struct BleMeshCheckEnd {
  BracketEnd end = BracketEnd::no_fail;
  BleEvaluation run;  // its sequence is 0: not a bisection step
  // The verdict at the finer mesh differs from the end's own (d_no_fail now fails, d_fail now
  // holds); null when the finer run has no outcome (error: never counted, SPEC §5).
  std::optional<bool> verdict_changed;
};

// A velocity's mesh check: its bracket ends at the finer mesh. mesh_sensitive is true when either
// end's verdict changed (d_c then moves with the mesh by at least the bracket's width), false when
// every end the search found was rerun and none changed, null while an end is still to run or ran
// in error.
struct BleMeshCheck {
  double shield_mesh_mm = 0;  // the finer mesh: the campaign's shield mesh / 2
  std::string projectile_mesh;  // the projectile rule at it, in words
  std::vector<BleMeshCheckEnd> ends;  // rerun so far, d_no_fail first
  std::optional<bool> mesh_sensitive;
};

// A velocity's transition scan (transition_scan.hpp): the grid around its d_c, the grid's runs, and
// the failure transition fitted to every run at the velocity with an outcome (the search's steps
// and the grid's, each run once).
struct BleTransition {
  std::vector<double> grid_mm;  // the grid of this velocity's d_c; empty while the search runs
  std::vector<BleEvaluation> runs;  // the grid's runs stored so far, by diameter (sequence 0)
  bool complete = false;  // every grid diameter has run
  double wall_s = 0;  // solver wall time of the grid's runs (a stored run counts its own)
  FailureTransition fit;
  std::optional<double> d50_vs_empirical_pct;  // 100 (d50 - empirical) / empirical
  // Whether the grid reaches past the zone where the verdicts mix: its smallest diameter holds and
  // its largest fails. false: the transition may extend beyond the grid (widen half_width_pct);
  // null until the grid is complete or when an end's run has no outcome.
  std::optional<bool> covers_transition;
};

struct BleVelocity {
  double velocity_km_s = 0;
  CampaignState state = CampaignState::queued;
  std::optional<double> d_c_mm, d_no_fail_mm, d_fail_mm;  // the bracket [no fail, fail] and its d_c
  int runs = 0;
  std::optional<double> empirical_d_c_mm;
  std::optional<double> d_c_vs_empirical_pct;  // 100 (d_c - empirical) / empirical
  std::string empirical_note;  // where the empirical curve is extrapolated; "" none
  std::vector<BleAnomaly> anomalies;
  double wall_s = 0;  // solver wall time of its runs
  double max_energy_error = 0;  // worst energy error of its runs that ended ok
  std::vector<BleEvaluation> evaluations;
  std::optional<BleMeshCheck> mesh_check;  // when the campaign asked for one (mesh_check)
  std::optional<BleTransition> transition;  // when the campaign asked for a transition scan
};

struct BleCurve {
  std::int64_t campaign_id = 0;
  std::string name;
  CampaignState state = CampaignState::queued;
  std::string error;  // the campaign's, "" when none
  std::string created_at, updated_at;
  std::string shield;  // the shield scene's name
  nlohmann::json tolerance_mm;  // as the campaign document gives them (null when absent)
  nlohmann::json diameter_bracket_mm;
  // The mesh every run had (mesh_rule.hpp), as the document gives it: null for a campaign stored
  // before the rule (its runs set the whole mesh from the diameter).
  nlohmann::json shield_mesh_mm;
  nlohmann::json projectile_elements_per_diameter;
  std::string projectile_mesh;  // the projectile rule in words; "" when the document has none
  bool mesh_check = false;  // the campaign reruns its bracket ends at shield_mesh_mm / 2
  nlohmann::json transition_scan;  // the document's {"points", "half_width_pct"}; null: no scan
  std::string empirical_curve;  // which equations, cited
  std::vector<BleVelocity> velocities;  // by velocity
  // The empirical curve drawn beside the simulated brackets: (km/s, mm) every 0.25 km/s, 1..14.
  std::vector<std::pair<double, double>> empirical_curve_points;
  int runs = 0;  // the searches' and the transition scans' runs (a run in both counts twice)
  double run_wall_s = 0;
};

// Throws StoreError when no campaign has this id.
BleCurve ble_curve(RunStore& store, std::int64_t campaign_id);

// The `hvi ble --json` document (to_json of the curve), and the parts of it the campaign status
// and the critical-diameter study show.
nlohmann::json to_json(const BleAnomaly& anomaly);
nlohmann::json to_json(const BleEvaluation& evaluation);
nlohmann::json to_json(const BleMeshCheck& check);
nlohmann::json to_json(const BleTransition& transition);
nlohmann::json to_json(const BleVelocity& velocity);
nlohmann::json to_json(const BleCurve& curve);

}  // namespace hvi
