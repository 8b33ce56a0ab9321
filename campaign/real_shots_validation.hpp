#pragma once
// The real Whipple shots run as scenes (campaign/real_shots.hpp), the test of the classification
// (SPEC §6): which shots, and each one's simulated outcome beside the experiment's.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "real_shots.hpp"
#include "run_result.hpp"
#include "run_store.hpp"

namespace hvi {

struct RealShotResult {
  RealShot shot;
  // Read back from the run's document (the store's or a fresh run's, SPEC §8).
  RunStatus status = RunStatus::error;
  Outcome outcome = Outcome::none;
  std::optional<StopReason> stop_reason;
  std::string error;
  double wall_s = 0, energy_error = 0;
  bool reused = false;
  nlohmann::json evidence;  // the run's outcome evidence (null for no_failure): what the wall showed

  // The run ended ok with an outcome (a run in error is never scored, SPEC §5).
  bool has_outcome() const { return status == RunStatus::ok && outcome != Outcome::none && outcome != Outcome::error; }
  // SPEC §5's failure: perforation or spall.
  bool fails() const { return outcome == Outcome::perforation || outcome == Outcome::spall; }
};

// Every `every`-th shot of `all`, then at most the first `limit` of those (0: all of them).
std::vector<RealShot> select_real_shots(const std::vector<RealShot>& all, int every, int limit);

// Runs each shot's scene (real_shot_scene of `whipple`) on `jobs` threads, stored in and reused
// from `store` when it is given; `progress` gets one line per finished shot. `wall_s` receives
// the wall time of the whole set.
std::vector<RealShotResult> run_real_shots(const std::vector<RealShot>& shots, const nlohmann::json& whipple,
                                           RunStore* store, int jobs,
                                           const std::function<void(const std::string&)>& progress, double& wall_s);

// "P" (the rear wall perforated) or "NP".
const char* perforation_text(bool perforated);

}  // namespace hvi
