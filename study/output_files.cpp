#include "output_files.hpp"

#include <cmath>

namespace hvi::study {

using nlohmann::json;

std::optional<double> json_number(const json& value) {
  if (!value.is_number()) return std::nullopt;
  const double x = value.get<double>();
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}

std::optional<double> json_number(const json& object, const std::string& key) {
  if (!object.is_object() || !object.contains(key)) return std::nullopt;
  return json_number(object[key]);
}

bool all_numbers_finite(const json& document) {
  if (document.is_number_float()) return std::isfinite(document.get<double>());
  if (document.is_structured()) {
    for (const json& child : document)
      if (!all_numbers_finite(child)) return false;
  }
  return true;
}

}  // namespace hvi::study
