#pragma once
// The identity of a stored run (the store's `input_hash` column): SHA-256 of a canonical document
// holding everything the result depends on —
//   - the resolved scene (every --set applied, defaults filled: input_hash.hpp),
//   - the content of every material file the scene names (a scene says "aa6061-t6"; editing that
//     file changes the physics without changing the scene),
//   - the solver build that runs it (solver_build.hpp: release + a fingerprint of the solver's
//     sources).
// So a stored run is reused only by the same scene, the same material data and the same solver;
// after any of them changes, the run is made again (the old one stays in the store, unreused).
#include <string>

#include <nlohmann/json.hpp>

namespace hvi {

// The document behind the key: {"scene": ..., "materials": {name: file content or null when the
// file cannot be read}, "solver": solver_build}.
nlohmann::json run_identity(const nlohmann::json& resolved_scene, const std::string& solver_build);

// input_hash(run_identity(...)): 64 lowercase hex digits.
std::string run_key(const nlohmann::json& resolved_scene, const std::string& solver_build);

}  // namespace hvi
