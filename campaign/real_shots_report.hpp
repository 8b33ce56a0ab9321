#pragma once
// What `hvi validate whipple` reports: per real shot the experiment, our outcome (perforation = P;
// spall or no_failure = NP, since the experiments record rear-wall perforation) and the
// Christiansen equation's, and the hit rates of both, as whipple.md and whipple.json.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "real_shots_scan.hpp"
#include "real_shots_validation.hpp"

namespace hvi {

// The reference file of the normal shots, as a report's header names it.
inline constexpr const char* development_shots_file =
    "reference/whipple_experiments_dev.csv (Swift et al., AFML-TR-67-324, -68-257)";

struct RealShotsReport {
  std::string markdown;
  nlohmann::json document;
  int errors = 0;  // runs in error: neither right nor wrong, counted apart
};

// `shots_file`: the reference file the shots came from, as the report's header names it.
RealShotsReport real_shots_report(const std::vector<RealShotResult>& results, double wall_s, int jobs,
                                  const std::vector<std::string>& overrides,
                                  const std::string& shots_file = development_shots_file);

// The same shots scored by P(fail) from their grids (real_shots_scan.hpp): per shot the verdict at
// every grid diameter, P(fail) at the shot's own, our call (P above 1/2, NP below, none at 1/2), the
// single run's and the equation's; the hit rates and Brier scores of all three.
RealShotsReport real_shots_scan_report(const std::vector<RealShotScan>& scans, const TransitionScanParams& params,
                                       double wall_s, int jobs, const std::vector<std::string>& overrides,
                                       const std::string& shots_file = development_shots_file);

}  // namespace hvi
