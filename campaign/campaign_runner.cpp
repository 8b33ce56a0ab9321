#include "campaign_runner.hpp"

#include "run_result.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "bisection.hpp"
#include "printf_string.hpp"
#include "solver_build.hpp"
#include "transition_scan.hpp"

namespace hvi {
namespace {

using nlohmann::json;

// A bracket end to rerun at the finer mesh.
struct MeshCheckStep {
  BracketEnd end;
  double diameter_mm;
};

// One velocity's search and its place in the campaign.
struct VelocityWork {
  double velocity_km_s = 0;
  std::optional<CriticalDiameterSearch> search;
  int next_sequence = 0;
  int in_flight = 0;  // its runs being solved now: one for the search or the mesh check, any for the scan
  double empirical_mm = std::nan("");
  double wall_s = 0;
  // The mesh check (spec.mesh_check): the bracket ends already rerun at the finer mesh.
  bool mesh_check = false;
  std::vector<MeshCheckStep> mesh_checked;
  // The transition scan (spec.transition_scan): its grid diameters run, and those being run now.
  std::optional<TransitionScanParams> scan;
  double d_lo_mm = 0, d_hi_mm = 0;
  std::vector<double> scanned, scanning;
};

// What a worker runs next for a velocity.
enum class StepKind { search, mesh_check, scan };
struct NextStep {
  StepKind kind = StepKind::search;
  double diameter_mm = 0;
  BracketEnd end = BracketEnd::no_fail;  // the mesh check's
};

// The bracket ends the mesh check has still to rerun at the finer mesh once the search has ended
// (d_no_fail first); none while the search runs. The ends are the search's final ones, so a resumed
// campaign asks for the same diameters and finds their runs stored.
std::vector<MeshCheckStep> mesh_checks_due(const VelocityWork& w) {
  std::vector<MeshCheckStep> due;
  if (!w.mesh_check || !w.search->done()) return due;
  const BisectionResult r = w.search->result();
  for (const MeshCheckStep step : {MeshCheckStep{BracketEnd::no_fail, r.no_fail_mm.value_or(NAN)},
                                   MeshCheckStep{BracketEnd::fail, r.fail_mm.value_or(NAN)}}) {
    if (!std::isfinite(step.diameter_mm)) continue;  // the search never found this end
    const bool checked = std::any_of(w.mesh_checked.begin(), w.mesh_checked.end(), [&](const MeshCheckStep& c) {
      return c.end == step.end && c.diameter_mm == step.diameter_mm;
    });
    if (!checked) due.push_back(step);
  }
  return due;
}

std::optional<MeshCheckStep> next_mesh_check(const VelocityWork& w) {
  const std::vector<MeshCheckStep> due = mesh_checks_due(w);
  return due.empty() ? std::nullopt : std::optional(due.front());
}

bool contains(const std::vector<double>& diameters, double d) {
  return std::find(diameters.begin(), diameters.end(), d) != diameters.end();
}

// The scan's grid diameters still to run once the search has found d_c (none before, none without
// d_c), those in flight excluded. The grid depends only on d_c, so a resumed campaign asks for the
// same diameters and finds their runs stored.
std::vector<double> scan_due(const VelocityWork& w) {
  std::vector<double> due;
  if (!w.scan || !w.search->done()) return due;
  const std::optional<double> d_c = w.search->result().critical_diameter_mm;
  if (!d_c) return due;
  for (const double d : transition_scan_diameters(*w.scan, *d_c, w.d_lo_mm, w.d_hi_mm))
    if (!contains(w.scanned, d) && !contains(w.scanning, d)) due.push_back(d);
  return due;
}

// The search's steps, then the mesh check's, one at a time (each depends on the one before); then
// the scan's, any number at once (they depend only on d_c). None while a step that must come first
// is in flight.
std::optional<NextStep> next_step(const VelocityWork& w) {
  if (!w.search->done()) {
    if (w.in_flight > 0) return std::nullopt;
    return NextStep{StepKind::search, *w.search->next_diameter()};
  }
  if (const std::optional<MeshCheckStep> check = next_mesh_check(w)) {
    if (w.in_flight > 0) return std::nullopt;
    return NextStep{StepKind::mesh_check, check->diameter_mm, check->end};
  }
  const std::vector<double> due = scan_due(w);
  if (due.empty()) return std::nullopt;
  return NextStep{StepKind::scan, due.front()};
}

// Nothing left to run or running at this velocity: its search, its mesh check and its scan have
// ended.
bool finished(const VelocityWork& w) { return w.in_flight == 0 && !next_step(w); }

// Runs done at this velocity: the search's, the mesh check's and the scan's.
int runs_done(const VelocityWork& w) {
  return w.search->result().runs + static_cast<int>(w.mesh_checked.size() + w.scanned.size());
}

// Runs done and still to go, for the progress line: the bisection of the current edge, or of the
// whole bracket plus two probes when no edge is known yet (bisection.hpp states both costs), plus
// the mesh check's (two while the search runs) and the scan's (its points while the search runs:
// at most, since a grid point may be a stored run).
int runs_planned(const VelocityWork& w) {
  const BisectionResult r = w.search->result();
  if (r.status != SearchStatus::running)
    return runs_done(w) + static_cast<int>(mesh_checks_due(w).size() + scan_due(w).size() + w.scanning.size());
  const BisectionParams& p = w.search->params();
  const double width = r.no_fail_mm && r.fail_mm ? *r.fail_mm - *r.no_fail_mm : p.d_hi_mm - p.d_lo_mm;
  const int bisections =
      width > p.tolerance_mm ? static_cast<int>(std::floor(std::log2(width / p.tolerance_mm))) + 1 : 0;
  return runs_done(w) + bisections + (r.no_fail_mm && r.fail_mm ? 0 : 2) + (w.mesh_check ? 2 : 0) +
         (w.scan ? w.scan->points : 0);
}

// The words of a run for a progress line: its outcome, or its status and error.
std::string outcome_text(const StoredRun& run) {
  std::string text = run.outcome.empty() ? run.status : run.outcome;
  if (run.status != "ok") text += ": " + run.error;
  return text;
}

VelocityResult velocity_result(std::int64_t campaign_id, const VelocityWork& w, CampaignState state) {
  const BisectionResult r = w.search->result();
  VelocityResult v;
  v.campaign_id = campaign_id;
  v.velocity_km_s = w.velocity_km_s;
  v.state = state;
  v.d_c_mm = r.critical_diameter_mm;
  v.d_no_fail_mm = r.no_fail_mm;
  v.d_fail_mm = r.fail_mm;
  v.runs = r.runs;
  if (std::isfinite(w.empirical_mm)) v.empirical_d_c_mm = w.empirical_mm;
  v.anomalies = json::array();
  for (const Anomaly& a : r.anomalies)
    v.anomalies.push_back({{"kind", anomaly_name(a.kind)}, {"diameter_mm", a.diameter_mm}, {"message", a.message}});
  // A search that ended without d_c says why, once (the search may have named it already).
  if (r.status != SearchStatus::running && r.status != SearchStatus::converged && !r.reason.empty()) {
    const std::string kind = search_status_name(r.status);
    const bool named =
        std::any_of(v.anomalies.begin(), v.anomalies.end(), [&](const json& a) { return a["kind"] == kind; });
    if (!named) v.anomalies.push_back({{"kind", kind}, {"message", r.reason}});
  }
  return v;
}

}  // namespace

RunOutcome verdict_of(const StoredRun& run) {
  if (parse_run_status(run.status) != RunStatus::ok)
    return RunOutcome::errored(run.error.empty() ? "run in error" : run.error);
  const std::optional<Outcome> outcome = parse_outcome(run.outcome);
  if (outcome == Outcome::perforation || outcome == Outcome::spall) return RunOutcome::failed();
  if (outcome == Outcome::no_failure) return RunOutcome::held();
  return RunOutcome::errored("run has no outcome (is classify.enabled on?)");
}

int max_runs_in_flight(const CampaignSpec& spec) {
  return static_cast<int>(spec.velocities_km_s.size()) * (spec.transition_scan ? spec.transition_scan->points : 1);
}

std::int64_t create_or_find_campaign(RunStore& store, const CampaignSpec& spec) {
  // A stored campaign with the same document is resumed unless another solver build made some of
  // its steps: its curve is that solver's, and replaying its steps would mix two solvers' outcomes
  // in one search. Then a new campaign starts; the old one stays, with its curve, for comparison.
  return store.find_or_create_campaign(spec.name, spec.to_json(), solver_build());
}

CampaignState run_campaign(RunStore& store, std::int64_t campaign_id, const CampaignOptions& options) {
  const auto campaign = store.get_campaign(campaign_id);
  if (!campaign) throw StoreError("no campaign with id " + std::to_string(campaign_id));
  auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  const auto is_cancelled = [&] { return options.cancel && options.cancel->load(); };

  std::vector<VelocityWork> work;
  std::mutex mutex;  // guards `work`
  std::condition_variable changed;
  std::string failure;
  try {
    const CampaignSpec spec = campaign_from_json(campaign->spec, "", campaign->name);
    store.set_campaign_state(campaign_id, CampaignState::running);
    // Searches, with their stored steps replayed in order: the resume (see the header).
    for (double v : spec.velocities_km_s) {
      VelocityWork w;
      w.velocity_km_s = v;
      w.empirical_mm = empirical_critical_diameter_mm(spec.shield, v);
      BisectionParams params;
      params.d_lo_mm = spec.d_lo_mm;
      params.d_hi_mm = spec.d_hi_mm;
      params.tolerance_mm = spec.tolerance_mm;
      params.estimate_mm = w.empirical_mm;
      w.search.emplace(params);
      for (const CampaignRun& step : store.runs_of(campaign_id, v)) {
        w.search->record(step.diameter_mm, verdict_of(step.run));
        w.wall_s += step.run.wall_s;
        w.next_sequence = step.sequence + 1;
      }
      w.mesh_check = spec.mesh_check;
      if (w.mesh_check) {
        // Stored mesh-check runs count only at this campaign's finer mesh (next_mesh_check matches
        // the diameter too).
        const double finer_mm = finer_mesh(spec.mesh_rule).shield_mesh_mm;
        for (const MeshCheckRun& check : store.mesh_checks_of(campaign_id, v))
          if (check.shield_mesh_mm == finer_mm) w.mesh_checked.push_back({check.end, check.diameter_mm});
      }
      w.scan = spec.transition_scan;
      w.d_lo_mm = spec.d_lo_mm;
      w.d_hi_mm = spec.d_hi_mm;
      if (w.scan)
        for (const ScanRun& scanned : store.scan_runs_of(campaign_id, v)) w.scanned.push_back(scanned.diameter_mm);
      store.upsert_velocity(
          velocity_result(campaign_id, w, finished(w) ? CampaignState::done : CampaignState::running));
      if (w.next_sequence > 0)
        say(printf_string("campaign %lld: v = %g km/s: %d stored runs replayed", static_cast<long long>(campaign_id), v,
                          w.next_sequence));
      work.push_back(std::move(w));
    }

    LocalExecutor local;
    RunExecutor& executor = options.executor ? *options.executor : local;
    const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    // A cluster takes every run that can be in flight at once; here, `jobs` at a time.
    const int max_parallel = max_runs_in_flight(spec);
    const int jobs = executor.runs_elsewhere() ? max_parallel : std::max(1, options.jobs > 0 ? options.jobs : cores);
    const int parallel_runs = std::min(jobs, max_parallel);
    // The cores are split between runs in parallel and threads per run: fewer parallel runs than
    // jobs leave cores to each run's element loops (the 3D formulation's; issue 15).
    const int threads_per_run = std::max(1, (options.jobs > 0 ? options.jobs : cores) / std::max(1, parallel_runs));
    auto worker = [&] {
      std::unique_lock lock(mutex);
      while (failure.empty() && !is_cancelled()) {
        // The velocity with the fewest runs that waits for one: spreads the jobs evenly.
        VelocityWork* next = nullptr;
        std::optional<NextStep> step;
        bool any_busy = false;
        for (VelocityWork& w : work) {
          any_busy = any_busy || w.in_flight > 0;
          const std::optional<NextStep> candidate = next_step(w);
          if (!candidate) continue;
          if (!next || runs_done(w) + w.in_flight < runs_done(*next) + next->in_flight) {
            next = &w;
            step = candidate;
          }
        }
        if (!next) {
          if (!any_busy) return;  // every search (and mesh check, and scan) has ended
          changed.wait(lock);
          continue;
        }
        VelocityWork& w = *next;
        ++w.in_flight;
        const double d = step->diameter_mm;
        if (step->kind == StepKind::scan) w.scanning.push_back(d);
        const int sequence = w.next_sequence;
        const MeshRule finer = finer_mesh(spec.mesh_rule);
        const json scene = step->kind == StepKind::mesh_check ? campaign_run_scene(spec, w.velocity_km_s, d, finer)
                                                              : campaign_run_scene(spec, w.velocity_km_s, d);
        lock.unlock();
        bool reused = false;
        StoredRun run;
        std::string thrown;
        try {
          run = executor.execute(store, define_run(scene), is_cancelled, &reused, threads_per_run);
          if (run.id != 0) {
            if (step->kind == StepKind::mesh_check)
              store.link_mesh_check_run({campaign_id, w.velocity_km_s, step->end, d, finer.shield_mesh_mm, run.id});
            else if (step->kind == StepKind::scan) store.link_scan_run(campaign_id, w.velocity_km_s, d, run.id);
            else store.link_run(campaign_id, w.velocity_km_s, sequence, d, run.id);
          }
        } catch (const std::exception& e) {
          thrown = e.what();
        }
        lock.lock();
        --w.in_flight;
        if (step->kind == StepKind::scan) w.scanning.erase(std::find(w.scanning.begin(), w.scanning.end(), d));
        changed.notify_all();
        if (!thrown.empty()) {
          failure = thrown;
          return;
        }
        if (run.id == 0) return;  // cancelled: nothing stored, the step is redone on resume
        if (step->kind == StepKind::mesh_check) {
          w.mesh_checked.push_back({step->end, d});
        } else if (step->kind == StepKind::scan) {
          w.scanned.push_back(d);
        } else {
          w.search->record(d, verdict_of(run));
          w.next_sequence = sequence + 1;
        }
        w.wall_s += reused ? 0.0 : run.wall_s;
        const bool velocity_done = finished(w);
        try {
          store.upsert_velocity(
              velocity_result(campaign_id, w, velocity_done ? CampaignState::done : CampaignState::running));
        } catch (const std::exception& e) {
          failure = e.what();
          return;
        }
        int done_all = 0, planned_all = 0;
        for (const VelocityWork& x : work) {
          done_all += runs_done(x);
          planned_all += runs_planned(x);
        }
        const BisectionResult r = w.search->result();
        std::string line = printf_string("campaign %lld: v = %g km/s: run %d/~%d ", static_cast<long long>(campaign_id),
                                         w.velocity_km_s, runs_done(w), runs_planned(w));
        if (step->kind == StepKind::mesh_check)
          line += printf_string("mesh check of d_%s = %.4f mm at shield mesh %g mm", to_string(step->end).c_str(), d,
                                finer.shield_mesh_mm);
        else if (step->kind == StepKind::scan) line += printf_string("transition scan d = %.4f mm", d);
        else line += printf_string("d = %.4f mm", d);
        line += printf_string(" -> %s (%.1f s%s); all velocities %d/~%d runs", outcome_text(run).c_str(), run.wall_s,
                              reused ? ", stored run reused" : "", done_all, planned_all);
        if (step->kind == StepKind::search && w.search->done())
          line += r.critical_diameter_mm ? printf_string("; d_c = %.4f mm in [%.4f, %.4f]", *r.critical_diameter_mm,
                                                         *r.no_fail_mm, *r.fail_mm)
                                         : "; no d_c: " + r.reason;
        say(line);
      }
    };
    std::vector<std::thread> threads;
    for (int i = 0; i < parallel_runs; ++i) threads.emplace_back(worker);
    for (std::thread& t : threads) t.join();
  } catch (const std::exception& e) {
    failure = e.what();
  }

  try {
    if (!failure.empty()) {
      store.set_campaign_state(campaign_id, CampaignState::error, failure);
      return CampaignState::error;
    }
    if (is_cancelled()) {
      for (const VelocityWork& w : work)
        if (!finished(w)) store.upsert_velocity(velocity_result(campaign_id, w, CampaignState::cancelled));
      store.set_campaign_state(campaign_id, CampaignState::cancelled);
      return CampaignState::cancelled;
    }
    store.set_campaign_state(campaign_id, CampaignState::done);
  } catch (const std::exception& e) {
    say(std::string("campaign: cannot record the final state: ") + e.what());
    return CampaignState::error;
  }
  return CampaignState::done;
}

}  // namespace hvi
