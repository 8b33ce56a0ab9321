#include "transition_scan.hpp"

#include <algorithm>

#include "bisection.hpp"
#include "config_error.hpp"
#include "json_reader.hpp"

namespace hvi {

std::vector<double> transition_scan_diameters(const TransitionScanParams& params, double d_c_mm, double d_lo_mm,
                                              double d_hi_mm) {
  std::vector<double> grid;
  const double w = params.half_width_pct / 100.0;
  for (int i = 0; i < params.points; ++i) {
    const double d = d_c_mm * (1.0 + w * (2.0 * i / (params.points - 1) - 1.0));
    grid.push_back(std::clamp(on_diameter_grid(d), d_lo_mm, d_hi_mm));
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  return grid;
}

std::optional<TransitionScanParams> transition_scan_from_json(const nlohmann::json* value) {
  if (!value || value->is_null() || (value->is_boolean() && !value->get<bool>())) return std::nullopt;
  TransitionScanParams params;
  if (value->is_boolean()) return params;
  if (!value->is_object())
    throw ConfigError("transition_scan",
                      "must be true, false or {\"points\": n, \"half_width_pct\": w} (got " + brief(*value) + ")");
  ObjectReader r(*value, "transition_scan");
  params.points = static_cast<int>(r.integer("points", params.points, 3, 101));
  params.half_width_pct = r.number("half_width_pct", params.half_width_pct, gt_le(0.0, 90.0));
  r.finish();
  return params;
}

nlohmann::json to_json(const TransitionScanParams& params) {
  return {{"points", params.points}, {"half_width_pct", params.half_width_pct}};
}

}  // namespace hvi
