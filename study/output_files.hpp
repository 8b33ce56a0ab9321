#pragma once
// JSON values in result files: null where a number is absent or not finite (finite_or_null and
// value_or_null, common/json_values.hpp). The files are written with write_atomically
// (common/atomic_write.hpp).
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "atomic_write.hpp"
#include "json_values.hpp"

namespace hvi::study {

// Reading numbers back from result documents: the value when it is a finite number, else nullopt
// (null, absent, or not a number).
std::optional<double> json_number(const nlohmann::json& value);
std::optional<double> json_number(const nlohmann::json& object, const std::string& key);

// True when every number anywhere in the document is finite (nlohmann stores a NaN as a float
// and would print it as null: the check is on the values, before printing).
bool all_numbers_finite(const nlohmann::json& document);

}  // namespace hvi::study
