#include "study_config.hpp"

#include <filesystem>

#include "config_error.hpp"

namespace hvi::study {

namespace fs = std::filesystem;
using nlohmann::json;

bool is_study_document(const json& document) { return document.is_object() && document.contains("study"); }

std::vector<std::string> read_assignments(ObjectReader& reader, const std::string& key) {
  std::vector<std::string> out;
  const json* value = reader.find(key);
  if (!value) return out;
  if (!value->is_array())
    throw ConfigError(reader.field(key), "must be an array of \"key.path=value\" strings (got " + brief(*value) + ")");
  for (std::size_t i = 0; i < value->size(); ++i) {
    const json& item = (*value)[i];
    if (!item.is_string() || item.get<std::string>().find('=') == std::string::npos)
      throw ConfigError(element_path(reader.field(key), i), "must be a \"key.path=value\" string (got " + brief(item) + ")");
    out.push_back(item.get<std::string>());
  }
  return out;
}

std::string read_scene_path(ObjectReader& reader, const std::string& document_path) {
  const std::string given = reader.string("scene");
  fs::path path(given);
  if (path.is_relative()) path = fs::path(document_path).parent_path() / path;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw ConfigError(reader.field("scene"), "no such scene file " + path.string());
  return path.lexically_normal().string();
}

}  // namespace hvi::study
