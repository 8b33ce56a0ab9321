#include "scene_variant.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "config_error.hpp"
#include "json_reader.hpp"
#include "material_io.hpp"
#include "scene_io.hpp"

namespace hvi::study {

namespace {

using nlohmann::json;

bool all_digits(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return c >= '0' && c <= '9'; });
}

// The node at a dotted path with [i] indices ("blocks[0].material"), or nullptr when the path does
// not lead anywhere (apply_override then reports the problem with its own message).
json* find_node(json& root, const std::string& path) {
  json* node = &root;
  std::size_t i = 0;
  while (i < path.size()) {
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (!key.empty()) {
      if (node->is_object() && node->contains(key))
        node = &(*node)[key];
      else if (node->is_array() && all_digits(key) && key.size() <= 9 && std::stoul(key) < node->size())
        node = &(*node)[std::stoul(key)];
      else
        return nullptr;
    }
    i = end == std::string::npos ? path.size() : end;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || !node->is_array()) return nullptr;
      const std::string index = path.substr(i + 1, close - i - 1);
      if (index.empty() || !all_digits(index) || index.size() > 9 ||
          std::stoul(index) >= node->size())
        return nullptr;
      node = &(*node)[std::stoul(index)];
      i = close + 1;
    }
    if (i < path.size() && path[i] == '.') ++i;
  }
  return node;
}

// Replaces every material named by a string at `prefix` (a path ending in ".material" or equal to
// "material") by its file's object, keeping the name it was known by.
void inline_named_material(json& root, const std::string& material_path_in_scene) {
  json* node = find_node(root, material_path_in_scene);
  if (!node || !node->is_string()) return;
  const std::string name = node->get<std::string>();
  const std::string file = material_path(name, material_path_in_scene);  // refuses a non-plain name
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw ConfigError(material_path_in_scene, "unknown material \"" + name + "\" (no file " + file + ")");
  json object = load_json_file(file);
  if (!object.is_object()) throw ConfigError(material_path_in_scene, "material file " + file + " is not an object");
  if (!object.contains("name")) object["name"] = name;
  *node = std::move(object);
}

// Splits at commas outside brackets, braces and strings.
std::vector<std::string> split_top_level(const std::string& text) {
  std::vector<std::string> parts;
  std::string current;
  int depth = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      current += c;
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (c == ',' && depth == 0) {
      parts.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  parts.push_back(current);
  return parts;
}

}  // namespace

void apply_study_override(json& scene, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq != std::string::npos) {
    const std::string path = assignment.substr(0, eq);
    // The material segment: "material." at the start or ".material." inside the path.
    std::size_t at = path.rfind(".material.");
    std::string prefix;
    if (at != std::string::npos) prefix = path.substr(0, at + 9);
    else if (path.rfind("material.", 0) == 0) prefix = "material";
    if (!prefix.empty()) inline_named_material(scene, prefix);
  }
  apply_override(scene, assignment);
}

json variant_json(const std::string& scene_path, const std::vector<std::string>& assignments) {
  json root = load_json_file(scene_path);
  for (const std::string& a : assignments) apply_study_override(root, a);
  return root;
}

Scene variant_scene(const json& resolved, const std::string& scene_path) {
  Scene scene = scene_from_json(resolved, std::filesystem::path(scene_path).stem().string());
  scene.source_path = scene_path;
  return scene;
}

ParamValues parse_param(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos)
    throw ConfigError("--param", "expected PATH=V1,V2,... (got \"" + text + "\")");
  ParamValues p;
  p.path = text.substr(0, eq);
  if (p.path.empty()) throw ConfigError("--param", "empty key path (expected PATH=V1,V2,...)");
  const std::string list = text.substr(eq + 1);
  if (list.empty()) throw ConfigError(p.path, "--param gives no values (expected PATH=V1,V2,...)");
  p.values = split_top_level(list);
  for (const std::string& v : p.values)
    if (v.empty()) throw ConfigError(p.path, "--param has an empty value in \"" + list + "\"");
  return p;
}

std::vector<double> parse_sizes(const std::string& text, const std::string& field, std::size_t min_count) {
  std::vector<double> sizes;
  for (const std::string& item : split_top_level(text)) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(x) || !(x > 0) || x > 50)
      throw ConfigError(field, "each size must be a number > 0 and <= 50 mm (got \"" + item + "\")");
    if (std::find(sizes.begin(), sizes.end(), x) != sizes.end())
      throw ConfigError(field, "size " + item + " is given twice");
    sizes.push_back(x);
  }
  if (sizes.size() < min_count)
    throw ConfigError(field, "needs at least " + std::to_string(min_count) + " sizes (got " +
                                 std::to_string(sizes.size()) + ")");
  return sizes;
}

}  // namespace hvi::study
