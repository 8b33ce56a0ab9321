#pragma once
// The critical diameter as a function of mesh size (issue 6, item 1): the same campaign (SPEC §6:
// a bisection on the projectile diameter per velocity, campaign/) run once per mesh size, so the
// bracket [d_no_fail, d_fail] and d_c can be read against the mesh. Each campaign runs at exactly
// its size h: shield_mesh_mm = h, and the projectile rule off (projectile_elements_per_diameter
// 0: the projectile at h as well), so the whole mesh refines together.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ble_curve.hpp"
#include "campaign_spec.hpp"
#include "report_doc.hpp"

namespace hvi::study {

struct CriticalDiameterSpec {
  std::string name;
  std::string description;
  std::string campaign_path;  // a campaign document (docs/campaign-format.md)
  std::vector<std::string> overrides;  // on the campaign document ("velocities_km_s=[7]", "tolerance_mm=0.5")
  std::vector<double> sizes_mm = {1.0, 0.5, 0.25, 0.125};
};

// {"study": "critical_diameter", "name", "description", "campaign", "set", "sizes_mm"}; `path`
// resolves a relative campaign path.
CriticalDiameterSpec critical_diameter_from_json(const nlohmann::json& document, const std::string& path);

struct CriticalDiameterStudy {
  CriticalDiameterSpec spec;
  std::vector<double> sizes_mm;  // coarse to fine
  std::vector<CampaignSpec> campaigns;  // one per size
  // Per size, after running: the curve its campaign left, or why there is none (error).
  struct Series {
    std::optional<BleCurve> curve;
    std::string error;
  };
  std::vector<Series> series;
  std::vector<double> wall_s;  // per size
  double total_wall_s = 0;
  int jobs = 1;
  std::string db_path;
  nlohmann::json machine;
};

// Validates every campaign (ConfigError naming the field; nothing has run).
CriticalDiameterStudy prepare_critical_diameter(const CriticalDiameterSpec& spec);

// Runs the campaigns (sizes on `jobs` threads) in the store at `db_path` (stored runs are reused).
void run_critical_diameter(CriticalDiameterStudy& study, const std::string& db_path, int jobs,
                           const std::function<void(const std::string&)>& progress);

nlohmann::json critical_diameter_json(const CriticalDiameterStudy& study);
std::vector<Block> critical_diameter_report(const nlohmann::json& document, const std::string& svg_path,
                                            int heading_level = 2);
std::string critical_diameter_svg(const nlohmann::json& document);

}  // namespace hvi::study
