#pragma once
// One variant of a scene for a study: the scene file's JSON with a list of "key.path=value"
// assignments applied, exactly like `hvi run --set` (hvi::apply_override, solver/scene_io.hpp; a
// path below a material given by name edits an inline copy of its file). Every variant is
// validated before any run starts; bad input is a ConfigError naming the field.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene.hpp"

namespace hvi::study {

// The scene file with the assignments applied, in order.
nlohmann::json variant_json(const std::string& scene_path, const std::vector<std::string>& assignments);

// Validates a variant: hvi::scene_from_json with the default name taken from the file stem.
Scene variant_scene(const nlohmann::json& resolved, const std::string& scene_path);

// `--param PATH=V1,V2,...`: the path and its values, split at the commas that are not inside a
// JSON array, object or string (`time.snapshots_us=[0,5],[0,7]` gives two values). Throws
// ConfigError("--param", ...) for a missing '=', an empty path or an empty value.
struct ParamValues {
  std::string path;
  std::vector<std::string> values;
};
ParamValues parse_param(const std::string& text);

// Sizes from a comma-separated list ("1,0.5,0.25"): each a finite number > 0; at least `min_count`
// distinct values. Throws ConfigError(field, ...).
std::vector<double> parse_sizes(const std::string& text, const std::string& field, std::size_t min_count);

}  // namespace hvi::study
