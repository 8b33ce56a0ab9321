#include "run_or_reuse.hpp"

#include <cmath>
#include <string>

#include "run_result_json.hpp"
#include "scene_io.hpp"
#include "solver.hpp"
#include "solver_build.hpp"

namespace hvi {

using nlohmann::json;

NewRun stored_form(const RunDefinition& run, const RunResult& result) {
  NewRun stored;
  stored.key = run.key;
  stored.input = run.scene;
  stored.solver_version = solver_build();
  // The store keeps the words of SPEC §8 (db/ knows no solver types).
  stored.status = to_string(result.status);
  if (result.status != RunStatus::ok) stored.error = result.error;
  stored.outcome = to_string(result.outcome);
  // The document's evidence exists only beside an outcome; without one the column stays null.
  if (result.outcome != Outcome::none) stored.evidence = to_json(result.evidence);
  stored.measurements = to_json(result.measurements);
  stored.result = to_json(result);
  // A non-finite wall time is written null in the document, and stored as 0.
  stored.wall_s = std::isfinite(result.wall_s) ? result.wall_s : 0.0;
  return stored;
}

StoredRun run_or_reuse(RunStore& store, const RunDefinition& run, const std::function<bool()>& cancelled, bool* reused,
                       int threads) {
  if (reused) *reused = false;
  if (auto stored = store.find_run(run.key)) {
    if (reused) *reused = true;
    return *stored;
  }
  NewRun stored;
  try {
    const Scene scene = scene_from_json(run.scene, run.scene.value("name", "scene"));
    RunOptions options;
    options.cancelled = cancelled;
    options.threads = threads;
    const RunResult result = hvi::run(scene, options);
    if (result.stop_reason == StopReason::cancelled) {
      StoredRun r;
      r.status = "error";
      r.error = "cancelled";
      r.result = to_json(result);
      return r;
    }
    stored = stored_form(run, result);
  } catch (const ConfigError& e) {
    // The same input always fails the same way: stored as a run in error, never an outcome.
    stored.key = run.key;
    stored.input = run.scene;
    stored.solver_version = solver_build();
    stored.status = "error";
    stored.error = std::string("bad scene: ") + e.what();
    stored.outcome = "error";
    stored.result = {
        {"status", "error"}, {"error", stored.error}, {"outcome", "error"}, {"stop_reason", "error"}, {"wall_s", 0.0}};
  }
  return store.put_run(stored);
}

StoredRun run_or_reuse(RunStore& store, const json& resolved_scene, const std::function<bool()>& cancelled,
                       bool* reused, int threads) {
  return run_or_reuse(store, define_run(resolved_scene), cancelled, reused, threads);
}

}  // namespace hvi
