#include "ble_curve.hpp"

#include <algorithm>
#include <cmath>

#include "campaign_spec.hpp"
#include "json_values.hpp"
#include "mesh_rule.hpp"
#include "transition_scan.hpp"

namespace hvi {
namespace {

using nlohmann::json;

// The stored anomalies (campaign_velocities.anomalies_json), as the campaign runner wrote them.
std::vector<BleAnomaly> anomalies_from(const json& stored) {
  std::vector<BleAnomaly> out;
  if (!stored.is_array()) return out;
  for (const json& a : stored) {
    BleAnomaly anomaly;
    anomaly.kind = a.value("kind", "");
    if (const auto it = a.find("diameter_mm"); it != a.end() && it->is_number())
      anomaly.diameter_mm = it->get<double>();
    anomaly.message = a.value("message", "");
    out.push_back(std::move(anomaly));
  }
  return out;
}

BleEvaluation evaluation_of(const CampaignRun& step) {
  BleEvaluation e;
  e.sequence = step.sequence;
  e.diameter_mm = step.diameter_mm;
  e.run_id = step.run.id;
  // The store's words (SPEC §8); a word this build does not know reads as an error.
  e.status = parse_run_status(step.run.status).value_or(RunStatus::error);
  e.outcome = parse_outcome(step.run.outcome).value_or(Outcome::error);
  e.stop_reason = parse_stop_reason(step.run.result.value("stop_reason", ""));
  e.energy_error = step.run.result.value("energy_error", 0.0);
  e.wall_s = step.run.wall_s;
  e.error = step.run.error;
  return e;
}

// Whether a run's outcome fails (perforation, spall) or holds (no_failure); none for no outcome.
std::optional<bool> fails(const BleEvaluation& e) {
  if (e.status != RunStatus::ok) return std::nullopt;
  if (e.outcome == Outcome::perforation || e.outcome == Outcome::spall) return true;
  if (e.outcome == Outcome::no_failure) return false;
  return std::nullopt;
}

// The mesh rule of a stored campaign document, when it has one.
std::optional<MeshRule> mesh_rule_of(const json& spec) {
  const json h = spec.value("shield_mesh_mm", json()), n = spec.value("projectile_elements_per_diameter", json());
  if (!h.is_number() || !n.is_number()) return std::nullopt;
  return MeshRule{h.get<double>(), n.get<double>()};
}

// The mesh check of one velocity: the stored reruns of its current bracket ends at the finer mesh
// (a rerun of an older bracket end, or at another mesh, is not this campaign's check).
BleMeshCheck mesh_check_of(RunStore& store, const VelocityResult& v, const MeshRule& rule) {
  const MeshRule finer = finer_mesh(rule);
  BleMeshCheck check;
  check.shield_mesh_mm = finer.shield_mesh_mm;
  check.projectile_mesh = projectile_rule_text(finer);
  const std::vector<MeshCheckRun> stored = store.mesh_checks_of(v.campaign_id, v.velocity_km_s);
  bool changed = false, all_known = true;
  for (const BracketEnd end : {BracketEnd::no_fail, BracketEnd::fail}) {
    const std::optional<double> d = end == BracketEnd::no_fail ? v.d_no_fail_mm : v.d_fail_mm;
    if (!d) continue;  // the search never found this end: nothing to rerun
    const auto found = std::find_if(stored.begin(), stored.end(), [&](const MeshCheckRun& m) {
      return m.end == end && m.diameter_mm == *d && m.shield_mesh_mm == finer.shield_mesh_mm;
    });
    if (found == stored.end()) {
      all_known = false;
      continue;
    }
    BleMeshCheckEnd e;
    e.end = end;
    e.run = evaluation_of(CampaignRun{0, found->diameter_mm, found->run});
    if (const std::optional<bool> f = fails(e.run)) e.verdict_changed = *f != (end == BracketEnd::fail);
    changed = changed || e.verdict_changed.value_or(false);
    all_known = all_known && e.verdict_changed.has_value();
    check.ends.push_back(std::move(e));
  }
  if (changed) check.mesh_sensitive = true;
  else if (all_known && !check.ends.empty()) check.mesh_sensitive = false;
  return check;
}

// The transition scan of one velocity: the grid of its d_c, the grid's stored runs, and the fit over
// those and the search's steps (`row.evaluations`), each run once.
BleTransition transition_of(RunStore& store, const VelocityResult& v, const BleVelocity& row,
                            const TransitionScanParams& params, const json& spec) {
  BleTransition t;
  const std::vector<double> bracket = spec.value("diameter_bracket_mm", std::vector<double>{0.5, 10.0});
  if (v.d_c_mm) t.grid_mm = transition_scan_diameters(params, *v.d_c_mm, bracket.at(0), bracket.at(1));
  for (const ScanRun& scan : store.scan_runs_of(v.campaign_id, v.velocity_km_s)) {
    t.runs.push_back(evaluation_of(CampaignRun{0, scan.diameter_mm, scan.run}));
    t.wall_s += scan.run.wall_s;
  }
  t.complete = !t.grid_mm.empty() && std::all_of(t.grid_mm.begin(), t.grid_mm.end(), [&](double d) {
    return std::any_of(t.runs.begin(), t.runs.end(), [&](const BleEvaluation& e) { return e.diameter_mm == d; });
  });
  std::vector<TransitionPoint> points;
  std::vector<std::int64_t> counted;
  for (const std::vector<BleEvaluation>* runs :
       {&row.evaluations, static_cast<const std::vector<BleEvaluation>*>(&t.runs)})
    for (const BleEvaluation& e : *runs) {
      const std::optional<bool> f = fails(e);
      if (!f || std::find(counted.begin(), counted.end(), e.run_id) != counted.end()) continue;
      counted.push_back(e.run_id);
      points.push_back({e.diameter_mm, *f});
    }
  t.fit = fit_failure_transition(points);
  if (t.fit.d50_mm && v.empirical_d_c_mm)
    t.d50_vs_empirical_pct = 100.0 * (*t.fit.d50_mm - *v.empirical_d_c_mm) / *v.empirical_d_c_mm;
  if (t.complete) {
    const auto at = [&](double d) {
      return fails(
          *std::find_if(t.runs.begin(), t.runs.end(), [&](const BleEvaluation& e) { return e.diameter_mm == d; }));
    };
    const std::optional<bool> low = at(t.grid_mm.front()), high = at(t.grid_mm.back());
    if (low && high) t.covers_transition = !*low && *high;
  }
  return t;
}

}  // namespace

BleCurve ble_curve(RunStore& store, std::int64_t campaign_id) {
  const auto campaign = store.get_campaign(campaign_id);
  if (!campaign) throw StoreError("no campaign with id " + std::to_string(campaign_id));
  BleCurve curve;
  curve.campaign_id = campaign->id;
  curve.name = campaign->name;
  curve.state = campaign->state;
  curve.error = campaign->error;
  curve.created_at = campaign->created_at;
  curve.updated_at = campaign->updated_at;
  const json& spec = campaign->spec;
  curve.shield = spec.value("shield", json::object()).value("name", "");
  curve.tolerance_mm = spec.value("tolerance_mm", json());
  curve.diameter_bracket_mm = spec.value("diameter_bracket_mm", json());
  curve.shield_mesh_mm = spec.value("shield_mesh_mm", json());
  curve.projectile_elements_per_diameter = spec.value("projectile_elements_per_diameter", json());
  const std::optional<MeshRule> mesh_rule = mesh_rule_of(spec);
  if (mesh_rule) curve.projectile_mesh = projectile_rule_text(*mesh_rule);
  curve.mesh_check = spec.value("mesh_check", false) && mesh_rule;
  const std::optional<TransitionScanParams> scan =
      spec.contains("transition_scan") ? transition_scan_from_json(&spec["transition_scan"]) : std::nullopt;
  if (scan) curve.transition_scan = to_json(*scan);
  curve.empirical_curve = spec.value("shield", json::object()).contains("rear_wall")
                              ? "Christiansen Whipple (NASA/TM-2009-214785 eqs 4-23..4-26)"
                              : "Christiansen single wall, k = 2.2 (NASA/TM-2009-214785 eqs 4-1..4-6)";
  for (const VelocityResult& v : store.velocities_of(campaign_id)) {
    BleVelocity row;
    row.velocity_km_s = v.velocity_km_s;
    row.state = v.state;
    row.d_c_mm = v.d_c_mm;
    row.d_no_fail_mm = v.d_no_fail_mm;
    row.d_fail_mm = v.d_fail_mm;
    row.runs = v.runs;
    row.empirical_d_c_mm = v.empirical_d_c_mm;
    row.anomalies = anomalies_from(v.anomalies);
    if (v.d_c_mm && v.empirical_d_c_mm)
      row.d_c_vs_empirical_pct = 100.0 * (*v.d_c_mm - *v.empirical_d_c_mm) / *v.empirical_d_c_mm;
    if (spec.contains("shield")) empirical_critical_diameter_mm(spec["shield"], v.velocity_km_s, &row.empirical_note);
    // Each answer with its cost and its error: the runs behind the bracket.
    for (const CampaignRun& step : store.runs_of(campaign_id, v.velocity_km_s)) {
      row.evaluations.push_back(evaluation_of(step));
      const BleEvaluation& e = row.evaluations.back();
      row.wall_s += e.wall_s;
      if (e.status == RunStatus::ok) row.max_energy_error = std::max(row.max_energy_error, e.energy_error);
    }
    if (curve.mesh_check) row.mesh_check = mesh_check_of(store, v, *mesh_rule);
    curve.run_wall_s += row.wall_s;
    curve.runs += v.runs;
    if (scan) {
      row.transition = transition_of(store, v, row, *scan, spec);
      curve.run_wall_s += row.transition->wall_s;
      curve.runs += static_cast<int>(row.transition->runs.size());
    }
    curve.velocities.push_back(std::move(row));
  }
  if (spec.contains("shield"))
    for (double v = 1.0; v <= 14.0 + 1e-9; v += 0.25) {
      const double d = empirical_critical_diameter_mm(spec["shield"], v);
      if (std::isfinite(d)) curve.empirical_curve_points.emplace_back(v, d);
    }
  return curve;
}

json to_json(const BleAnomaly& a) {
  json anomaly = {{"kind", a.kind}, {"message", a.message}};
  if (a.diameter_mm) anomaly["diameter_mm"] = *a.diameter_mm;
  return anomaly;
}

json to_json(const BleEvaluation& e) {
  json step = {{"sequence", e.sequence},
               {"diameter_mm", e.diameter_mm},
               {"run_id", e.run_id},
               {"status", to_string(e.status)},
               {"outcome", e.outcome == Outcome::none ? json() : json(to_string(e.outcome))},
               {"stop_reason", e.stop_reason ? to_string(*e.stop_reason) : ""},
               {"energy_error", e.energy_error},
               {"wall_s", e.wall_s}};
  if (!e.error.empty()) step["error"] = e.error;
  return step;
}

json to_json(const BleMeshCheck& check) {
  json doc = {{"shield_mesh_mm", check.shield_mesh_mm}, {"projectile_mesh", check.projectile_mesh}};
  // Each end under its name; null until it has run (or when the search never found it).
  doc["d_no_fail"] = nullptr;
  doc["d_fail"] = nullptr;
  for (const BleMeshCheckEnd& e : check.ends) {
    json end = to_json(e.run);
    end.erase("sequence");
    end["verdict_changed"] = value_or_null(e.verdict_changed);
    doc[e.end == BracketEnd::no_fail ? "d_no_fail" : "d_fail"] = std::move(end);
  }
  doc["mesh_sensitive"] = value_or_null(check.mesh_sensitive);
  return doc;
}

json to_json(const BleVelocity& v) {
  json anomalies = json::array(), runs = json::array();
  for (const BleAnomaly& a : v.anomalies) anomalies.push_back(to_json(a));
  for (const BleEvaluation& e : v.evaluations) runs.push_back(to_json(e));
  json row = {{"velocity_km_s", v.velocity_km_s},
              {"state", to_string(v.state)},
              {"d_c_mm", value_or_null(v.d_c_mm)},
              {"d_no_fail_mm", value_or_null(v.d_no_fail_mm)},
              {"d_fail_mm", value_or_null(v.d_fail_mm)},
              {"runs", v.runs},
              {"empirical_d_c_mm", value_or_null(v.empirical_d_c_mm)},
              {"anomalies", std::move(anomalies)},
              {"d_c_vs_empirical_pct", value_or_null(v.d_c_vs_empirical_pct)},
              {"wall_s", v.wall_s},
              {"max_energy_error", v.max_energy_error},
              {"evaluations", std::move(runs)}};
  if (!v.empirical_note.empty()) row["empirical_note"] = v.empirical_note;
  row["mesh_check"] = v.mesh_check ? to_json(*v.mesh_check) : json();
  row["transition"] = v.transition ? to_json(*v.transition) : json();
  return row;
}

json to_json(const BleTransition& t) {
  json runs = json::array();
  for (const BleEvaluation& e : t.runs) {
    json run = to_json(e);
    run.erase("sequence");
    runs.push_back(std::move(run));
  }
  return {{"grid_mm", t.grid_mm},
          {"runs", std::move(runs)},
          {"complete", t.complete},
          {"wall_s", t.wall_s},
          {"fit", to_json(t.fit)},
          {"d50_vs_empirical_pct", value_or_null(t.d50_vs_empirical_pct)},
          {"covers_transition", value_or_null(t.covers_transition)}};
}

json to_json(const BleCurve& curve) {
  json doc = {{"campaign_id", curve.campaign_id},
              {"name", curve.name},
              {"state", to_string(curve.state)},
              {"created_at", curve.created_at},
              {"updated_at", curve.updated_at}};
  if (!curve.error.empty()) doc["error"] = curve.error;
  doc["shield"] = curve.shield;
  doc["tolerance_mm"] = curve.tolerance_mm;
  doc["diameter_bracket_mm"] = curve.diameter_bracket_mm;
  doc["shield_mesh_mm"] = curve.shield_mesh_mm;
  doc["projectile_elements_per_diameter"] = curve.projectile_elements_per_diameter;
  doc["projectile_mesh"] = curve.projectile_mesh;
  doc["mesh_check"] = curve.mesh_check;
  doc["transition_scan"] = curve.transition_scan;
  doc["empirical_curve"] = curve.empirical_curve;
  json velocities = json::array();
  for (const BleVelocity& v : curve.velocities) velocities.push_back(to_json(v));
  doc["velocities"] = std::move(velocities);
  json points = json::array();
  for (const auto& [v, d] : curve.empirical_curve_points) points.push_back({v, d});
  doc["empirical_curve_points"] = std::move(points);
  doc["runs"] = curve.runs;
  doc["run_wall_s"] = curve.run_wall_s;
  return doc;
}

}  // namespace hvi
