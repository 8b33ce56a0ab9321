#pragma once
// How much text a submitted document may carry (issue 14, item 2). Every string in a scene or a
// campaign is a name, a choice or free text for people (`description`); none needs more than a few
// KiB, and each is stored with the work (twenty 1 MiB descriptions were a megabyte of store each).
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace hvi::server {

constexpr std::size_t max_text_bytes = 4096;  // one string value
constexpr std::size_t max_key_bytes = 128;  // one object key (every real key is a short name)

// Throws ApiError 400 naming the field (its dotted path from `field`, "" at the top) of the first
// string over max_text_bytes, or the object holding a key over max_key_bytes.
void check_text_sizes(const nlohmann::json& document, const std::string& field = "");

}  // namespace hvi::server
