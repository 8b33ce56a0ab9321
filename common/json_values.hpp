#pragma once
// JSON values of numbers that may be absent: null where a number is absent or not finite (JSON has
// no NaN; a consumer must never mistake one for a measurement). Shared by the result files of the
// studies (study/output_files.hpp), the BLE curve and the failure-transition fit (campaign/).
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

namespace hvi {

inline nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
inline nlohmann::json value_or_null(const std::optional<double>& x) {
  return x ? finite_or_null(*x) : nlohmann::json();
}
inline nlohmann::json value_or_null(const std::optional<bool>& b) { return b ? nlohmann::json(*b) : nlohmann::json(); }

}  // namespace hvi
