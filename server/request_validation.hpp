#pragma once
// Untrusted input from the wire turned into validated work, or refused with an ApiError naming the
// field (SPEC §7): request bodies (campaign documents and scenes) and ids in paths. Everything a
// request can say goes through here before it reaches the store or a worker.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "campaign_spec.hpp"

namespace hvi::server {

// Deepest nesting a body may have: far beyond any scene or campaign, far below what recursive JSON
// code (validation messages, hashing) could not handle.
constexpr int max_body_nesting = 64;

// The body as JSON: 400 (field "body") when it is empty, not JSON, nested too deep or holds a number
// no double holds.
nlohmann::json parse_json_body(std::string_view body);

// A campaign document (docs/campaign-format.md), validated as `hvi campaign` validates a file, its
// strings held to text_limits.hpp. A
// shield given by path is read from the server's configs: it resolves against
// <configs>/campaigns (as the stock campaign files' "../scenes/x.json" do) and must stay inside
// <configs>; an absolute path or one that leaves it is refused (field "shield").
CampaignSpec campaign_request(std::string_view body);

// A scene (docs/scene-format.md), validated as `hvi run` validates a file, its strings held to
// text_limits.hpp; returns it as the run's resolved input.
nlohmann::json run_request(std::string_view body);

// An id in a path: a positive decimal integer written without sign or leading zeros, else nullopt
// (the caller answers 404: no such resource, whatever the segment says).
std::optional<std::int64_t> parse_id(std::string_view segment);

}  // namespace hvi::server
