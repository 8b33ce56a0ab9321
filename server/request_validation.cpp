#include "request_validation.hpp"

#include <filesystem>
#include <optional>

#include "api_error.hpp"
#include "config_error.hpp"
#include "data_dirs.hpp"  // config_file
#include "json_document.hpp"
#include "scene_io.hpp"
#include "text_limits.hpp"

namespace hvi::server {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A short quote of client text for a message (the body is JSON-escaped when sent).
std::string quoted(const std::string& text) {
  constexpr std::size_t limit = 80;
  return "'" + (text.size() > limit ? text.substr(0, limit) + "..." : text) + "'";
}

ApiError bad_field(const ConfigError& e) { return ApiError(400, e.field.empty() ? "body" : e.field, e.what()); }

// Where a shield path given over HTTP may point: see campaign_request. Resolved by config_file, so a
// link is followed before the check and the messages show only the client's own text.
fs::path shield_file(const std::string& text) {
  if (text.empty() || text.find('\0') != std::string::npos || fs::path(text).is_absolute())
    throw ApiError(
        400, "shield",
        "a shield path must be relative to the server's configs/campaigns folder (got " + quoted(text) + ")");
  std::optional<fs::path> resolved;
  try {
    resolved = config_file(fs::path("campaigns") / text, "shield");
  } catch (const ConfigError& e) {
    throw bad_field(e);
  }
  std::error_code ec;
  if (!resolved || !fs::is_regular_file(*resolved, ec))
    throw ApiError(400, "shield", "no scene file " + quoted(text) + " in the server's configs");
  return *resolved;
}

}  // namespace

json parse_json_body(std::string_view body) {
  if (body.empty()) throw ApiError(400, "body", "the request body is empty (a JSON object is expected)");
  try {
    return parse_json_document(body);  // the one reader: size, nesting and duplicate keys refused
  } catch (const ConfigError& e) {
    throw bad_field(e);  // a key given twice is named by its path, anything else is the body's
  }
}

CampaignSpec campaign_request(std::string_view body, const CostBudget& budget) {
  json doc = parse_json_body(body);
  check_text_sizes(doc);
  std::string shield_path;
  if (doc.is_object() && doc.contains("shield") && doc["shield"].is_string()) {
    shield_path = shield_file(doc["shield"].get<std::string>()).string();
    doc["shield"] = shield_path;
  }
  CampaignSpec spec;
  try {
    spec = campaign_from_json(doc, "", "campaign");
  } catch (const ConfigError& e) {
    // A shield file that is itself bad is reported against the field that named it, not the
    // server's file path.
    if (!shield_path.empty() && e.field == shield_path) throw ApiError(400, "shield", "shield: " + e.reason);
    throw bad_field(e);
  }
  if (const std::optional<ConfigError> over = over_budget(estimate_campaign_cost(spec), budget))
    throw ApiError(422, over->field, over->what());
  return spec;
}

json run_request(std::string_view body, const CostBudget& budget) {
  json scene = parse_json_body(body);
  if (!scene.is_object()) throw ApiError(400, "body", "a scene must be a JSON object");
  check_text_sizes(scene);
  Scene validated;
  try {
    validated = scene_from_json(scene);
  } catch (const ConfigError& e) {
    throw bad_field(e);
  }
  if (const std::optional<ConfigError> over = over_budget(estimate_run_cost(validated), budget))
    throw ApiError(422, over->field, over->what());
  return scene;
}

std::optional<std::int64_t> parse_id(std::string_view segment) {
  constexpr std::size_t max_digits = 18;  // every such number fits an int64
  if (segment.empty() || segment.size() > max_digits || segment.front() == '0') return std::nullopt;
  std::int64_t id = 0;
  for (const char c : segment) {
    if (c < '0' || c > '9') return std::nullopt;
    id = id * 10 + (c - '0');
  }
  return id;
}

}  // namespace hvi::server
