#pragma once
// One run through the store: the stored run with the same key, or the scene simulated and its
// result stored the moment it ends (SPEC §6).
#include <functional>

#include <nlohmann/json.hpp>

#include "run_key.hpp"
#include "run_result.hpp"
#include "run_store.hpp"

namespace hvi {

// The stored form of a finished run, built from the result's fields (not read back from its JSON):
// status, error, outcome, evidence, measurements and wall time, beside the whole `hvi run --json`
// document.
NewRun stored_form(const RunDefinition& run, const RunResult& result);

// Runs one scene, or returns the stored run with its key. `cancelled` as in RunOptions; a cancelled
// run is not stored and comes back with status "error", stop_reason "cancelled" and id 0.
// `threads`: RunOptions::threads (a 3D run's element loops; the result does not depend on it).
StoredRun run_or_reuse(RunStore& store, const RunDefinition& run, const std::function<bool()>& cancelled = {},
                       bool* reused = nullptr, int threads = 1);

// The same for a resolved scene: define_run, then run_or_reuse.
StoredRun run_or_reuse(RunStore& store, const nlohmann::json& resolved_scene,
                       const std::function<bool()>& cancelled = {}, bool* reused = nullptr, int threads = 1);

}  // namespace hvi
