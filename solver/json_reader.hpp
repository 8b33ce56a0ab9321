#pragma once
// Strict reading of JSON config objects (scenes, materials): every field is read by name with its
// type and physical range checked, and a key nobody asked for is refused ("unknown key"), so a typo
// never silently falls back to a default. Errors are ConfigError naming the dotted field path.
#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "config_error.hpp"
#include "json_document.hpp"  // load_json_file, parse_json_document: the one reader of documents

namespace hvi {

// A closed, open or half-open interval of accepted values. Bounds are always finite, so a range
// check also refuses huge numbers. A label (e.g. "room_temperature_k") names a bound that comes
// from another field, so the message says which.
struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  std::string lo_label = {}, hi_label = {};

  bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
  std::string describe() const;  // "must be > 0 and <= 100"
};

inline Range gt_le(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
inline Range ge_le(double lo, double hi) { return {lo, hi, false, false}; }  // [lo, hi]
inline Range gt_lt(double lo, double hi) { return {lo, hi, true, true}; }  // (lo, hi)

// A name that is safe as a file stem or directory name: 1-100 letters, digits, '.', '_', '-', not
// starting with '.' (so it cannot climb out of configs/materials or out/).
bool is_plain_name(const std::string& name);

// Dotted path of a key below a parent path ("" is the root).
std::string child_path(const std::string& parent, const std::string& key);
// Path of an array element: "blocks" + 1 -> "blocks[1]".
std::string element_path(const std::string& array, std::size_t index);
// A short rendering of a JSON value for messages ("got ...").
std::string brief(const nlohmann::json& value);

// Checks on one value; `field` is its path, used in the error.
double as_number(const nlohmann::json& value, const std::string& field, const Range& range);
long as_integer(const nlohmann::json& value, const std::string& field, long lo, long hi);
bool as_boolean(const nlohmann::json& value, const std::string& field);
std::string as_string(const nlohmann::json& value, const std::string& field);
std::string as_choice(const nlohmann::json& value, const std::string& field,
                      std::initializer_list<const char*> choices);
// An array of numbers; `count` 0 accepts any length (including empty).
std::vector<double> as_numbers(const nlohmann::json& value, const std::string& field, std::size_t count,
                               const Range& range);
std::vector<long> as_integers(const nlohmann::json& value, const std::string& field, std::size_t count, long lo,
                              long hi);

// Reads one JSON object. Each accessor marks its key as known; finish() then refuses any key that
// was present but never asked for. The object must outlive the reader.
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& object, std::string path);

  const std::string& path() const { return path_; }
  std::string field(const std::string& key) const { return child_path(path_, key); }
  bool has(const std::string& key) const { return object_->contains(key); }

  // Raw access: nullptr when absent / "is required" error when absent.
  const nlohmann::json* find(const std::string& key);
  const nlohmann::json& require(const std::string& key);

  double number(const std::string& key, const Range& range);
  double number(const std::string& key, double fallback, const Range& range);
  long integer(const std::string& key, long lo, long hi);
  long integer(const std::string& key, long fallback, long lo, long hi);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, std::initializer_list<const char*> choices);
  std::string choice(const std::string& key, const std::string& fallback, std::initializer_list<const char*> choices);
  std::vector<double> numbers(const std::string& key, std::size_t count, const Range& range);
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback, std::size_t count,
                              const Range& range);
  std::vector<long> integers(const std::string& key, std::size_t count, long lo, long hi);

  // A required sub-object, or an optional one read as {} when absent (so its defaults apply).
  ObjectReader object(const std::string& key);
  ObjectReader section(const std::string& key);

  // Refuses the first key that no accessor asked for, suggesting a close known key.
  void finish() const;

 private:
  const nlohmann::json* object_;
  std::string path_;
  std::set<std::string> known_;
};

}  // namespace hvi
