#pragma once
// RunResult as the JSON of `hvi run --json` and <out>/summary.json (SPEC §8), plus diagnostics.
// Energies are J per radian of the axisymmetric model. Non-finite numbers are written as null:
// JSON has no NaN, and a consumer must never mistake one for a measurement.
#include <nlohmann/json.hpp>

#include "run_result.hpp"

namespace hvi {

nlohmann::json to_json(const RunResult& result);

}  // namespace hvi
