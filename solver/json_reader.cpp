#include "json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hvi {
namespace {

using nlohmann::json;

std::string format_number(double x) {
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

std::string bound(const char* op, double value, const std::string& label) {
  std::string text = std::string(op) + " ";
  return label.empty() ? text + format_number(value) : text + label + " (" + format_number(value) + ")";
}

const json& empty_object() {
  static const json empty = json::object();
  return empty;
}

// Levenshtein distance, for "did you mean" on unknown keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string Range::describe() const {
  return "must be " + bound(lo_open ? ">" : ">=", lo, lo_label) + " and " + bound(hi_open ? "<" : "<=", hi, hi_label);
}

bool is_plain_name(const std::string& name) {
  return !name.empty() && name.size() <= 100 && name.front() != '.' &&
         name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") ==
             std::string::npos;
}

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string element_path(const std::string& array, std::size_t index) {
  return array + "[" + std::to_string(index) + "]";
}

std::string brief(const json& value) {
  std::string text = value.dump();
  constexpr std::size_t limit = 40;
  if (text.size() > limit) text = text.substr(0, limit) + "...";
  return text;
}

double as_number(const json& value, const std::string& field, const Range& range) {
  if (!value.is_number()) throw ConfigError(field, "must be a number (got " + brief(value) + ")");
  const double x = value.get<double>();
  // JSON text cannot hold NaN or inf, but JSON built in code (campaigns, HTTP) can.
  if (!std::isfinite(x)) throw ConfigError(field, "must be a finite number");
  if (!range.contains(x)) throw ConfigError(field, range.describe() + " (got " + format_number(x) + ")");
  return x;
}

long as_integer(const json& value, const std::string& field, long lo, long hi) {
  if (!value.is_number()) throw ConfigError(field, "must be an integer (got " + brief(value) + ")");
  const double x = value.get<double>();
  // 4.0 is accepted as 4: JSON does not distinguish integers from numbers.
  if (!std::isfinite(x) || x != std::floor(x))
    throw ConfigError(field, "must be an integer (got " + brief(value) + ")");
  if (x < static_cast<double>(lo) || x > static_cast<double>(hi))
    throw ConfigError(
        field, "must be >= " + std::to_string(lo) + " and <= " + std::to_string(hi) + " (got " + brief(value) + ")");
  return static_cast<long>(x);
}

bool as_boolean(const json& value, const std::string& field) {
  if (!value.is_boolean()) throw ConfigError(field, "must be true or false (got " + brief(value) + ")");
  return value.get<bool>();
}

std::string as_string(const json& value, const std::string& field) {
  if (!value.is_string()) throw ConfigError(field, "must be a string (got " + brief(value) + ")");
  return value.get<std::string>();
}

std::string as_choice(const json& value, const std::string& field, std::initializer_list<const char*> choices) {
  const std::string text = as_string(value, field);
  std::string listed;
  for (const char* choice : choices) {
    if (text == choice) return text;
    listed += (listed.empty() ? "\"" : ", \"") + std::string(choice) + "\"";
  }
  throw ConfigError(field, "must be one of " + listed + " (got " + brief(value) + ")");
}

std::vector<double> as_numbers(const json& value, const std::string& field, std::size_t count, const Range& range) {
  if (!value.is_array() || (count > 0 && value.size() != count)) {
    const std::string what = count > 0 ? "an array of " + std::to_string(count) + " numbers" : "an array of numbers";
    throw ConfigError(field, "must be " + what + " (got " + brief(value) + ")");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i) out.push_back(as_number(value[i], element_path(field, i), range));
  return out;
}

std::vector<long> as_integers(const json& value, const std::string& field, std::size_t count, long lo, long hi) {
  if (!value.is_array() || (count > 0 && value.size() != count)) {
    const std::string what = count > 0 ? "an array of " + std::to_string(count) + " integers" : "an array of integers";
    throw ConfigError(field, "must be " + what + " (got " + brief(value) + ")");
  }
  std::vector<long> out;
  for (std::size_t i = 0; i < value.size(); ++i) out.push_back(as_integer(value[i], element_path(field, i), lo, hi));
  return out;
}

ObjectReader::ObjectReader(const json& object, std::string path) : object_(&object), path_(std::move(path)) {
  if (!object.is_object())
    throw ConfigError(path_.empty() ? "(top level)" : path_, "must be an object (got " + brief(object) + ")");
}

const json* ObjectReader::find(const std::string& key) {
  known_.insert(key);
  const auto it = object_->find(key);
  return it == object_->end() ? nullptr : &*it;
}

const json& ObjectReader::require(const std::string& key) {
  const json* value = find(key);
  if (!value) throw ConfigError(field(key), "is required");
  return *value;
}

double ObjectReader::number(const std::string& key, const Range& range) {
  return as_number(require(key), field(key), range);
}

double ObjectReader::number(const std::string& key, double fallback, const Range& range) {
  const json* value = find(key);
  return value ? as_number(*value, field(key), range) : fallback;
}

long ObjectReader::integer(const std::string& key, long lo, long hi) {
  return as_integer(require(key), field(key), lo, hi);
}

long ObjectReader::integer(const std::string& key, long fallback, long lo, long hi) {
  const json* value = find(key);
  return value ? as_integer(*value, field(key), lo, hi) : fallback;
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
  const json* value = find(key);
  return value ? as_boolean(*value, field(key)) : fallback;
}

std::string ObjectReader::string(const std::string& key) { return as_string(require(key), field(key)); }

std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
  const json* value = find(key);
  return value ? as_string(*value, field(key)) : fallback;
}

std::string ObjectReader::choice(const std::string& key, std::initializer_list<const char*> choices) {
  return as_choice(require(key), field(key), choices);
}

std::string ObjectReader::choice(const std::string& key, const std::string& fallback,
                                 std::initializer_list<const char*> choices) {
  const json* value = find(key);
  return value ? as_choice(*value, field(key), choices) : fallback;
}

std::vector<double> ObjectReader::numbers(const std::string& key, std::size_t count, const Range& range) {
  return as_numbers(require(key), field(key), count, range);
}

std::vector<double> ObjectReader::numbers(const std::string& key, const std::vector<double>& fallback,
                                          std::size_t count, const Range& range) {
  const json* value = find(key);
  return value ? as_numbers(*value, field(key), count, range) : fallback;
}

std::vector<long> ObjectReader::integers(const std::string& key, std::size_t count, long lo, long hi) {
  return as_integers(require(key), field(key), count, lo, hi);
}

ObjectReader ObjectReader::object(const std::string& key) { return ObjectReader(require(key), field(key)); }

ObjectReader ObjectReader::section(const std::string& key) {
  const json* value = find(key);
  return ObjectReader(value ? *value : empty_object(), field(key));
}

void ObjectReader::finish() const {
  for (const auto& [key, value] : object_->items()) {
    if (known_.count(key)) continue;
    std::string hint;
    std::size_t best = 3;  // suggest only near misses (a typo, a missing unit suffix)
    for (const std::string& candidate : known_) {
      // A key missing only its unit suffix ("diameter" for "diameter_mm") counts as a near miss.
      const bool unit_missing = candidate.rfind(key + "_", 0) == 0;
      const std::size_t score = unit_missing ? 1 : edit_distance(key, candidate);
      if (score < best) {
        best = score;
        hint = candidate;
      }
    }
    throw ConfigError(field(key), hint.empty() ? "unknown key" : "unknown key (did you mean \"" + hint + "\"?)");
  }
}

}  // namespace hvi
