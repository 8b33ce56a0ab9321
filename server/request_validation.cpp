#include "request_validation.hpp"

#include <algorithm>
#include <filesystem>

#include "api_error.hpp"
#include "config_error.hpp"
#include "material_io.hpp"  // config_dir
#include "scene_io.hpp"
#include "text_limits.hpp"

namespace hvi::server {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The deepest [ / { nesting of JSON text, strings skipped; counted on the text so that a hostile
// body is refused before a parser or a recursive walk ever sees it.
int nesting_depth(std::string_view text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

// A short quote of client text for a message (the body is JSON-escaped when sent).
std::string quoted(const std::string& text) {
  constexpr std::size_t limit = 80;
  return "'" + (text.size() > limit ? text.substr(0, limit) + "..." : text) + "'";
}

// Where a shield path given over HTTP may point: see campaign_request.
fs::path shield_file(const std::string& text) {
  std::error_code ec;
  const fs::path configs = fs::weakly_canonical(config_dir(), ec);
  if (ec)
    throw ApiError(400, "shield", "this server has no configs folder to read shield files from; send the scene inline");
  if (text.empty() || text.find('\0') != std::string::npos || fs::path(text).is_absolute())
    throw ApiError(
        400, "shield",
        "a shield path must be relative to the server's configs/campaigns folder (got " + quoted(text) + ")");
  const fs::path resolved = fs::weakly_canonical(configs / "campaigns" / text, ec);
  const fs::path inside = resolved.lexically_relative(configs);
  if (ec || inside.empty() || *inside.begin() == "..")
    throw ApiError(400, "shield",
                   "a shield path must stay inside the server's configs folder (got " + quoted(text) + ")");
  if (!fs::is_regular_file(resolved, ec))
    throw ApiError(400, "shield", "no scene file " + quoted(text) + " in the server's configs");
  return resolved;
}

ApiError bad_field(const ConfigError& e) { return ApiError(400, e.field.empty() ? "body" : e.field, e.what()); }

}  // namespace

json parse_json_body(std::string_view body) {
  if (body.empty()) throw ApiError(400, "body", "the request body is empty (a JSON object is expected)");
  if (nesting_depth(body) > max_body_nesting)
    throw ApiError(400, "body", "JSON nested deeper than " + std::to_string(max_body_nesting) + " levels");
  try {
    return json::parse(body);
  } catch (const json::exception& e) {
    // e.what() reads "[json.exception.parse_error.101] parse error at line 1, column 2: ...".
    const std::string message = e.what();
    const std::size_t start = message.find("] ");
    throw ApiError(400, "body",
                   "malformed JSON: " + (start == std::string::npos ? message : message.substr(start + 2)));
  }
}

CampaignSpec campaign_request(std::string_view body) {
  json doc = parse_json_body(body);
  check_text_sizes(doc);
  std::string shield_path;
  if (doc.is_object() && doc.contains("shield") && doc["shield"].is_string()) {
    shield_path = shield_file(doc["shield"].get<std::string>()).string();
    doc["shield"] = shield_path;
  }
  try {
    return campaign_from_json(doc, "", "campaign");
  } catch (const ConfigError& e) {
    // A shield file that is itself bad is reported against the field that named it, not the
    // server's file path.
    if (!shield_path.empty() && e.field == shield_path) throw ApiError(400, "shield", "shield: " + e.reason);
    throw bad_field(e);
  }
}

json run_request(std::string_view body) {
  json scene = parse_json_body(body);
  if (!scene.is_object()) throw ApiError(400, "body", "a scene must be a JSON object");
  check_text_sizes(scene);
  try {
    scene_from_json(scene);
  } catch (const ConfigError& e) {
    throw bad_field(e);
  }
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
