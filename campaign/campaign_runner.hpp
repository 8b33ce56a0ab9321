#pragma once
// Runs a stored campaign (SPEC §6): one critical-diameter search per velocity, velocities in
// parallel on `jobs` threads, every run looked up by its input hash before it is simulated and
// stored the moment it ends (run_or_reuse.hpp), every bisection step linked to the campaign by its
// sequence number.
//
// Mesh check (CampaignSpec::mesh_check): once a velocity's search has ended, its bracket ends
// d_no_fail and d_fail are rerun at finer_mesh(spec.mesh_rule) (half the shield mesh, the same
// projectile rule), each an ordinary run through the store linked by RunStore::link_mesh_check_run;
// the velocity is done when both have run. The BLE (ble_curve.hpp) says whether a verdict changed.
//
// Resume: the searches first replay the campaign's linked steps (RunStore::runs_of) in order, so a
// campaign killed at any moment (kill -9 included) continues from its first missing step; a run that
// was in flight was never stored and is simply run again. Nothing is lost or stored twice.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "bisection.hpp"  // RunOutcome
#include "ble_curve.hpp"  // the curve a campaign leaves (ble_curve)
#include "campaign_spec.hpp"
#include "run_executor.hpp"  // where each of its runs is solved
#include "run_store.hpp"

namespace hvi {

struct CampaignOptions {
  int jobs = 0;  // worker threads; 0: the machine's cores
  // One line per event ("v = 7 km/s: run 3/8 d = 4.2 mm -> perforation (5.1 s)"), for stderr.
  std::function<void(const std::string&)> progress;
  // Set (by another thread) to stop: running solves stop within a cycle, nothing half-done is
  // stored, and the campaign is left `cancelled` (resumable).
  const std::atomic<bool>* cancel = nullptr;
  // Where the solves run (run_executor.hpp); null: in this process, `jobs` at a time. An executor
  // that runs them elsewhere (a Slurm cluster) gets every velocity's next run at once: the
  // velocities are all in flight and each keeps its bisection order.
  RunExecutor* executor = nullptr;
};

// The verdict a stored run gives a search (SPEC §5: failure = perforation or spall; a run in error
// or without an outcome is never an outcome).
RunOutcome verdict_of(const StoredRun& run);

// How many of the campaign's runs can be in flight at once: one per velocity (its search and its
// mesh check go one run at a time), or a transition scan's points per velocity (they are
// independent). The runner never has more; its memory check (hvi campaign) counts this many.
int max_runs_in_flight(const CampaignSpec& spec);

// Creates the campaign, or finds the stored one with the same resolved document (to_json hash)
// whose steps this solver build made, so that repeating a command resumes or reuses it; atomic
// against other processes on the same file (RunStore::find_or_create_campaign). Returns its id.
std::int64_t create_or_find_campaign(RunStore& store, const CampaignSpec& spec);

// Runs (or resumes) campaign `campaign_id` to its end and returns its final state: done (every
// velocity's search ended; a search that could not bracket d_c says why in its anomalies),
// cancelled, or error (store or internal failure; the message is stored with the campaign).
CampaignState run_campaign(RunStore& store, std::int64_t campaign_id, const CampaignOptions& options = {});

}  // namespace hvi
