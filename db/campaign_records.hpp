#pragma once
// A campaign in the store (tables campaigns, campaign_velocities, campaign_runs): the document, each
// velocity's bracket, and each bisection step with the run behind it.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "store_states.hpp"
#include "stored_run.hpp"

namespace hvi {

struct Campaign {
  std::int64_t id = 0;
  std::string name;
  nlohmann::json spec;  // the campaign document as submitted (resolved)
  CampaignState state = CampaignState::queued;
  std::string error;  // message when state is error
  std::string created_at;
  std::string updated_at;
};

// One velocity of a campaign's BLE curve: the bisection's current or final bracket.
struct VelocityResult {
  std::int64_t campaign_id = 0;
  double velocity_km_s = 0;
  CampaignState state = CampaignState::queued;
  std::optional<double> d_c_mm;
  std::optional<double> d_no_fail_mm;  // largest diameter seen not to fail
  std::optional<double> d_fail_mm;  // smallest diameter seen to fail
  int runs = 0;
  std::optional<double> empirical_d_c_mm;  // Christiansen curve at this velocity
  nlohmann::json anomalies = nlohmann::json::array();  // e.g. non-monotonic outcomes in d
};

// One bisection step of a campaign velocity and the run behind it.
struct CampaignRun {
  int sequence = 0;
  double diameter_mm = 0;
  StoredRun run;
};

// One bracket end of a campaign velocity rerun at the next finer shield mesh (the mesh check).
struct MeshCheckLink {
  std::int64_t campaign_id = 0;
  double velocity_km_s = 0;
  BracketEnd end = BracketEnd::no_fail;
  double diameter_mm = 0;
  double shield_mesh_mm = 0;  // the finer mesh it ran at
  std::int64_t run_id = 0;
};

// The same, read back with its run.
struct MeshCheckRun {
  BracketEnd end = BracketEnd::no_fail;
  double diameter_mm = 0;
  double shield_mesh_mm = 0;
  StoredRun run;
};

// One run of a campaign velocity's transition scan (a grid diameter around its d_c).
struct ScanRun {
  double diameter_mm = 0;
  StoredRun run;
};

}  // namespace hvi
