#pragma once
// The identity of a run: SHA-256 of its resolved input in a canonical JSON form. Two inputs that
// mean the same scene (keys in another order, 1 written as 1.0) hash the same, so a repeated or
// resumed campaign finds the stored run instead of running it again (SPEC §6).
#include <string>

#include <nlohmann/json.hpp>

namespace hvi {

// Canonical text: object keys sorted (byte order), no whitespace, every number that a double holds
// exactly written as that double (1 and 1.0 both as 1.0; -0.0 as 0.0), strings as UTF-8.
std::string canonical_json(const nlohmann::json& value);

// Lowercase hex SHA-256 of canonical_json(resolved_input).
std::string input_hash(const nlohmann::json& resolved_input);

}  // namespace hvi
