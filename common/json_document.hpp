#pragma once
// The one reader of JSON documents (issue 14): scene, material, campaign and study files, `--set`
// values, HTTP bodies and the store's JSON columns all come through here, so every one of them has
// the same limits. A document is refused, never half read, when it is larger than max_json_bytes,
// nested deeper than max_json_nesting, gives a key twice in one object, or is not JSON; and a file
// is read only when it is a regular file, so a FIFO, a device or a directory is refused without
// blocking on it.
#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "config_error.hpp"

namespace hvi {

// Deepest [ / { nesting a document may have: far beyond any scene, campaign or stored result, far
// below what the recursive code that walks documents (validation messages, hashing, dump) can take.
inline constexpr int max_json_nesting = 64;

// Largest document: scenes and campaigns are a few kilobytes and a stored result a few more; the
// parsed form takes several times the text, so this also bounds what one document can cost.
inline constexpr std::size_t max_json_bytes = std::size_t{16} << 20;

// Parses one document. Refusals are ConfigErrors whose field is the dotted path of the key at fault
// for a duplicate key ("projectile.diameter_mm") and empty otherwise; the caller names the document
// (a file, "body", a --set key). The nesting is checked as the parser opens each level, so a hostile
// document costs no more than its first 65 brackets.
nlohmann::json parse_json_document(std::string_view text);

// Reads and parses a file; every refusal is a ConfigError whose field is the path and whose reason
// says what is wrong (for a duplicate key, the key's path first).
nlohmann::json load_json_file(const std::string& path);

}  // namespace hvi
