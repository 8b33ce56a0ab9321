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
#include "run_cost.hpp"

namespace hvi::server {

// The body as JSON, read by the one document reader (json_document.hpp): 400 (field "body") when it
// is empty, not JSON, larger than max_json_bytes, nested deeper than max_json_nesting (64) or holds
// a number no double holds; 400 naming the key's path when it gives a key twice in one object.
nlohmann::json parse_json_body(std::string_view body);

// A campaign document (docs/campaign-format.md), validated as `hvi campaign` validates a file, its
// strings held to text_limits.hpp. A
// shield given by path is read from the server's configs: it resolves against
// <configs>/campaigns (as the stock campaign files' "../scenes/x.json" do) and must stay inside
// <configs>; an absolute path or one that leaves it is refused (field "shield").
// Then its cost is estimated (run_cost.hpp): a campaign above `budget` is refused with 422 naming
// the field to change and giving the estimate.
CampaignSpec campaign_request(std::string_view body, const CostBudget& budget = {});

// A scene (docs/scene-format.md), validated as `hvi run` validates a file, its strings held to
// text_limits.hpp; returns it as the run's resolved input. A run whose cost estimate exceeds
// `budget` is refused with 422 (as above).
nlohmann::json run_request(std::string_view body, const CostBudget& budget = {});

// An id in a path: a positive decimal integer written without sign or leading zeros, else nullopt
// (the caller answers 404: no such resource, whatever the segment says).
std::optional<std::int64_t> parse_id(std::string_view segment);

}  // namespace hvi::server
