#include "status_documents.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "ble_curve.hpp"
#include "campaign_runner.hpp"
#include "campaign_spec.hpp"
#include "json_values.hpp"

namespace hvi::server {

using nlohmann::json;

json campaign_summary(const Campaign& c) {
  json line = {{"id", c.id},
               {"name", c.name},
               {"state", to_string(c.state)},
               {"velocities_km_s", c.spec.value("velocities_km_s", json::array())},
               {"created_at", c.created_at},
               {"updated_at", c.updated_at}};
  if (!c.error.empty()) line["error"] = c.error;
  return line;
}

std::optional<json> campaign_status(RunStore& store, std::int64_t campaign_id) {
  const std::optional<Campaign> campaign = store.get_campaign(campaign_id);
  if (!campaign) return std::nullopt;
  // The BLE curve already joins velocities and their runs; the status adds what is still queued.
  const BleCurve ble = ble_curve(store, campaign_id);
  json status = campaign_summary(*campaign);
  status["shield"] = ble.shield;
  status["diameter_bracket_mm"] = campaign->spec.value("diameter_bracket_mm", json());
  status["tolerance_mm"] = campaign->spec.value("tolerance_mm", json());
  // The mesh every run has, so that the numbers are read with it (campaign/mesh_rule.hpp).
  status["shield_mesh_mm"] = ble.shield_mesh_mm;
  status["projectile_elements_per_diameter"] = ble.projectile_elements_per_diameter;
  status["projectile_mesh"] = ble.projectile_mesh;
  status["mesh_check"] = ble.mesh_check;
  status["transition_scan"] = ble.transition_scan;

  std::map<double, const BleVelocity*> started;
  for (const BleVelocity& v : ble.velocities) started[v.velocity_km_s] = &v;
  std::vector<double> velocities = campaign->spec.value("velocities_km_s", std::vector<double>{});
  for (const auto& [v, row] : started)
    if (std::find(velocities.begin(), velocities.end(), v) == velocities.end()) velocities.push_back(v);
  std::sort(velocities.begin(), velocities.end());

  json rows = json::array(), errors = json::array();
  if (!campaign->error.empty()) errors.push_back({{"error", campaign->error}});
  int done = 0, running = 0, runs = 0;
  for (const double v : velocities) {
    const auto found = started.find(v);
    json row = {{"velocity_km_s", v},         {"state", "queued"},       {"runs", 0},
                {"d_c_mm", nullptr},          {"d_no_fail_mm", nullptr}, {"d_fail_mm", nullptr},
                {"anomalies", json::array()}, {"steps", json::array()},  {"mesh_check", nullptr},
                {"transition", nullptr}};
    // The empirical curve beside it (ble.md), from the campaign's shield: known before any run.
    const double empirical =
        campaign->spec.contains("shield") ? empirical_critical_diameter_mm(campaign->spec["shield"], v) : std::nan("");
    row["empirical_d_c_mm"] = std::isfinite(empirical) ? json(empirical) : json();
    if (found != started.end()) {
      const BleVelocity& b = *found->second;
      row["state"] = to_string(b.state);
      row["runs"] = b.runs;
      row["d_c_mm"] = value_or_null(b.d_c_mm);
      row["d_no_fail_mm"] = value_or_null(b.d_no_fail_mm);
      row["d_fail_mm"] = value_or_null(b.d_fail_mm);
      if (b.empirical_d_c_mm) row["empirical_d_c_mm"] = *b.empirical_d_c_mm;
      for (const BleAnomaly& a : b.anomalies) row["anomalies"].push_back(to_json(a));
      if (b.mesh_check) row["mesh_check"] = to_json(*b.mesh_check);
      if (b.transition) {
        row["transition"] = to_json(*b.transition);
        for (const BleEvaluation& e : b.transition->runs)
          if (e.status != RunStatus::ok)
            errors.push_back({{"velocity_km_s", v},
                              {"transition_scan", true},
                              {"diameter_mm", e.diameter_mm},
                              {"run_id", e.run_id},
                              {"error", e.error.empty() ? "run in error" : e.error}});
      }
      for (const BleEvaluation& e : b.evaluations) {
        row["steps"].push_back(to_json(e));
        if (e.status != RunStatus::ok)
          errors.push_back({{"velocity_km_s", v},
                            {"sequence", e.sequence},
                            {"diameter_mm", e.diameter_mm},
                            {"run_id", e.run_id},
                            {"error", e.error.empty() ? "run in error" : e.error}});
      }
    }
    done += row["state"] == "done";
    running += row["state"] == "running";
    runs += static_cast<int>(row["steps"].size());
    if (row["transition"].is_object()) runs += static_cast<int>(row["transition"]["runs"].size());
    rows.push_back(std::move(row));
  }
  status["progress"] = {{"velocities_total", velocities.size()},
                        {"velocities_done", done},
                        {"velocities_running", running},
                        {"runs", runs}};
  status["velocities"] = std::move(rows);
  status["errors"] = std::move(errors);
  return status;
}

std::optional<json> run_status(RunStore& store, std::int64_t request_id) {
  const std::optional<RunRequest> request = store.get_run_request(request_id);
  if (!request) return std::nullopt;
  json doc = json::object();
  if (request->run_id) {
    if (const std::optional<StoredRun> run = store.get_run(*request->run_id)) {
      if (run->result.is_object()) doc = run->result;
      doc["run_id"] = run->id;
      doc["stored_at"] = run->created_at;
    }
  }
  doc["id"] = request->id;
  doc["state"] = to_string(request->state);
  doc["input_hash"] = request->input_hash;
  doc["submitted_at"] = request->created_at;
  doc["updated_at"] = request->updated_at;
  if (!request->error.empty()) doc["error"] = request->error;
  return doc;
}

json stored_run_document(const StoredRun& run) {
  json doc = run.result.is_object() ? run.result : json::object();
  doc["id"] = run.id;
  doc["input_hash"] = run.input_hash;
  doc["status"] = run.status;
  if (!run.error.empty()) doc["error"] = run.error;
  doc["outcome"] = run.outcome.empty() ? json() : json(run.outcome);
  doc["evidence"] = run.evidence;
  doc["measurements"] = run.measurements;
  doc["wall_s"] = run.wall_s;
  doc["solver_build"] = run.solver_version;
  doc["stored_at"] = run.created_at;
  doc["input"] = run.input;
  return doc;
}

}  // namespace hvi::server
