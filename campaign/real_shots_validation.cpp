#include "real_shots_validation.hpp"

#include <mutex>

#include "campaign_runner.hpp"
#include "parallel_for.hpp"
#include "printf_string.hpp"
#include "run_or_reuse.hpp"
#include "run_result_json.hpp"
#include "scene_io.hpp"
#include "solver.hpp"

namespace hvi {

using nlohmann::json;

const char* perforation_text(bool perforated) { return perforated ? "P" : "NP"; }

std::vector<RealShot> select_real_shots(const std::vector<RealShot>& all, int every, int limit) {
  std::vector<RealShot> shots;
  for (std::size_t i = 0; i < all.size(); i += every) shots.push_back(all[i]);
  if (limit > 0 && static_cast<int>(shots.size()) > limit) shots.resize(limit);
  return shots;
}

std::vector<RealShotResult> run_real_shots(const std::vector<RealShot>& shots, const json& whipple, RunStore* store,
                                           int jobs, const std::function<void(const std::string&)>& progress,
                                           double& wall_s) {
  std::vector<RealShotResult> results(shots.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  wall_s = parallel_for(shots.size(), jobs, [&](std::size_t i) {
    RealShotResult& r = results[i];
    r.shot = shots[i];
    const json scene = real_shot_scene(whipple, shots[i]);
    const json doc =
        store ? run_or_reuse(*store, scene, {}, &r.reused).result : to_json(hvi::run(scene_from_json(scene, "shot")));
    // A word this build does not know reads as an error, never as an outcome.
    r.status = parse_run_status(doc.value("status", "error")).value_or(RunStatus::error);
    r.outcome = parse_outcome(doc.value("outcome", "")).value_or(Outcome::error);
    r.error = doc.value("error", "");
    r.stop_reason = parse_stop_reason(doc.value("stop_reason", ""));
    r.wall_s = doc.value("wall_s", 0.0);
    r.energy_error = doc.value("energy_error", 0.0);
    r.evidence = doc.value("evidence", json());
    std::lock_guard lock(progress_mutex);
    ++done;
    if (!progress) return;
    progress(printf_string(
        "shot %zu/%zu %s %s: d %.4g, V %.2f, t_b %.2f, S %.1f, t_w %.2f mm -> %s (exp %s, %.1f s%s)", done,
        shots.size(), r.shot.source.c_str(), r.shot.shot_id.c_str(), r.shot.diameter_mm, r.shot.velocity_km_s,
        r.shot.bumper_thickness_mm, r.shot.standoff_mm, r.shot.wall_thickness_mm,
        r.status == RunStatus::ok ? std::string(to_string(r.outcome)).c_str() : ("error: " + r.error).c_str(),
        perforation_text(r.shot.perforated), r.wall_s, r.reused ? ", stored" : ""));
  });
  return results;
}

}  // namespace hvi
