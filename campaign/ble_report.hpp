#pragma once
// The BLE curve for people: a text table and an SVG plot of the simulated brackets beside the
// empirical curve, both drawn from the `hvi ble --json` document (campaign_runner.hpp), so the
// command line, the server and the files show the same numbers.
#include <string>

#include <nlohmann/json.hpp>

namespace hvi {

// One row per velocity: d_c, its bracket, the empirical d_c and the difference, runs, wall time,
// worst energy error, anomalies.
std::string ble_table(const nlohmann::json& ble_doc);

// Diameter (mm) against velocity (km/s): the empirical curve as a line, each velocity's
// [d_no_fail, d_fail] bracket as a bar with d_c marked, and every run as a point (filled red:
// failed, open green: held, grey cross: error).
std::string ble_plot_svg(const nlohmann::json& ble_doc);

}  // namespace hvi
