#pragma once
// A campaign document (SPEC §6; docs/campaign-format.md): a shield scene, the velocities, the
// diameter bracket and the tolerance. Validated on load like a scene: an unknown key, a wrong type,
// an out-of-range value or a missing file is a ConfigError naming the field, before anything runs.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config_error.hpp"
#include "mesh_rule.hpp"
#include "transition_scan.hpp"

namespace hvi {

struct CampaignSpec {
  std::string name;
  // The shield scene, resolved (a path in the document is read and inlined, scene overrides
  // applied); every run of the campaign is this scene with the projectile's diameter and velocity,
  // the mesh size and the end time set by the rules below.
  nlohmann::json shield;
  std::vector<double> velocities_km_s;  // default 1..14 step 1
  double d_lo_mm = 0.5, d_hi_mm = 10.0;  // diameter_bracket_mm
  double tolerance_mm = 0.1;
  // Mesh rule (mesh_rule.hpp): one shield mesh for every run, the projectile from its diameter.
  // Resolved on load: shield_mesh_mm as the document gives it, else the shield scene's
  // mesh.size_mm, else default_shield_mesh_mm.
  MeshRule mesh_rule;
  // Rerun each velocity's bracket ends at the next finer shield mesh after its search (hvi campaign
  // --mesh-check; the BLE then says whether d_c moves with the mesh by at least the bracket).
  bool mesh_check = false;
  // After each velocity's search, run a grid of diameters around its d_c and fit the failure
  // transition (transition_scan.hpp; hvi campaign --transition-scan): none unless the document asks.
  std::optional<TransitionScanParams> transition_scan;
  // End-time rule: at least the time for material at this fraction of the impact speed to cross the
  // standoff plus the shield's own end time (a slow impact needs longer to reach the rear wall).
  double transit_speed_fraction = 0.5;

  // The campaign as stored: every default filled, the shield inlined. Its hash identifies the
  // campaign (the same document resumes the same campaign). "transition_scan" is written only when
  // the document asks for one, so a campaign stored before it existed keeps its hash.
  nlohmann::json to_json() const;
};

// Validates a campaign document. `base_dir` resolves a relative shield path; `default_name` names
// a document that has no "name".
CampaignSpec campaign_from_json(const nlohmann::json& doc, const std::string& base_dir,
                                const std::string& default_name = "campaign");
// Reads the file, applies the --set overrides ("shield.mesh.size_mm=0.5", "velocities_km_s=[3,7]")
// and validates.
CampaignSpec load_campaign(const std::string& path, const std::vector<std::string>& overrides = {});

// The resolved scene of one run: the shield with the projectile's diameter and velocity and the
// two rules applied. Deterministic, so a repeated request has the same input hash.
nlohmann::json campaign_run_scene(const CampaignSpec& spec, double velocity_km_s, double diameter_mm);
// The same at another mesh (the mesh check: finer_mesh(spec.mesh_rule)).
nlohmann::json campaign_run_scene(const CampaignSpec& spec, double velocity_km_s, double diameter_mm,
                                  const MeshRule& mesh);

// The Christiansen critical diameter (mm) of the shield at this velocity (normal impact): Whipple
// when the scene has a rear wall, single wall (k = 2.2) otherwise. NaN when the shield's materials
// are not ones the equations know; `note` then says why, or says "extrapolated" where it is.
double empirical_critical_diameter_mm(const nlohmann::json& shield, double velocity_km_s, std::string* note = nullptr);

}  // namespace hvi
