#pragma once
// The SQLite store of campaigns, runs and their results (SPEC §6, §7): one file (default hvi.db),
// shared by `hvi campaign`, `hvi ble` and `hvi serve`, each process with its own connection. It
// knows no solver: runs are found, put and queued by a key the caller computed (the campaign layer,
// campaign/run_key.hpp: the self-contained scene and the solver build).
//
// - A run is kept under its key in the column input_hash; put_run is insert-or-get, so a run whose
//   key is stored is reused, never duplicated, even when two processes race to store it. A run
//   made by another solver build, or with other material data, has another key: it stays in the
//   store but is never reused.
// - Every write is one transaction (WAL journal): a process killed at any moment (kill -9) leaves
//   either the whole write or none of it, and the next open recovers the file.
// - campaign_runs records each bisection step of a campaign velocity by its sequence number, so a
//   resumed campaign replays its stored steps and continues from the first missing one.
// - campaign_mesh_checks records the mesh check of a campaign velocity: its bracket ends rerun at
//   the next finer shield mesh (kept apart from the steps, which are the search's evidence).
// - campaign_scan_runs records the transition scan of a campaign velocity: the runs of the diameter
//   grid around its d_c (apart from the steps too).
// - work_queue is the server's queue: claim_next hands one queued item to one worker, and
//   requeue_stale returns the items of workers that died to the queue.
// - run_requests holds the server's single-run requests (POST /api/runs): `runs` only holds
//   finished runs, so a request waits here, by its key, until its run is stored.
//
// One RunStore is one connection; its methods are serialised by a mutex, so threads may share
// one, and separate RunStores (threads or processes) on one file are safe together. Its methods
// are implemented one file per table: store_schema.cpp (opening, migrations), runs_table.cpp,
// campaigns_table.cpp, work_queue_table.cpp, run_requests_table.cpp.
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign_records.hpp"
#include "input_hash.hpp"
#include "run_request.hpp"
#include "sqlite.hpp"
#include "store_states.hpp"
#include "stored_run.hpp"
#include "work_item.hpp"

namespace hvi {

class RunStore {
 public:
  // PRAGMA user_version of the file this code writes. 2 added run_requests, 3 campaign_mesh_checks,
  // 4 campaign_scan_runs (an older file is migrated on open: the new tables and indexes are created, nothing else
  // changes).
  static constexpr int schema_version = 4;

  // Opens or creates the file, in WAL mode with foreign keys on; creates the schema when absent
  // (idempotent, safe against a concurrent opener). Every open first runs SQLite's PRAGMA
  // quick_check and throws StoreDamaged when it finds the file damaged, before anything is read or
  // written. Throws StoreError when the file is not a database or carries a newer schema than this
  // binary knows. OpenMode::read_only (the commands that only read, `hvi ble`) writes nothing: the
  // file must exist and carry this binary's schema, and may be one this process cannot write.
  explicit RunStore(const std::string& path = "hvi.db",
                    std::chrono::milliseconds busy_timeout = std::chrono::seconds(30),
                    OpenMode mode = OpenMode::read_write);

  const std::string& path() const { return db_.path(); }

  // Runs, by the key their caller computed (NewRun::key).
  std::optional<StoredRun> find_run(const std::string& key);
  std::optional<StoredRun> get_run(std::int64_t id);
  // Insert-or-get in one transaction: when a run with the same key is already stored, that row is
  // returned unchanged (the first stored result wins).
  StoredRun put_run(const NewRun& run);
  // The solver builds of the runs linked to a campaign's steps (distinct, sorted): a campaign whose
  // steps another solver made is not resumed by this one (create_or_find_campaign).
  std::vector<std::string> solver_builds_of(std::int64_t campaign_id);

  // Campaigns.
  std::int64_t create_campaign(const std::string& name, const nlohmann::json& spec);
  // The campaign with this spec (same input_hash) whose steps were all made by `solver_build` (or
  // that has none yet), else a new one — found or created in one write transaction, so processes
  // racing on one file with the same document get one campaign.
  std::int64_t find_or_create_campaign(const std::string& name, const nlohmann::json& spec,
                                       const std::string& solver_build);
  std::optional<Campaign> get_campaign(std::int64_t id);
  std::vector<Campaign> list_campaigns();  // by id
  // Throws StoreError when no campaign has this id.
  void set_campaign_state(std::int64_t id, CampaignState state, const std::string& error = "");

  // Velocity results: insert or replace the row of (campaign_id, velocity_km_s). Velocities are
  // matched exactly, so pass the same double the campaign spec gave.
  void upsert_velocity(const VelocityResult& result);
  std::vector<VelocityResult> velocities_of(std::int64_t campaign_id);  // by velocity

  // Records bisection step `sequence` of (campaign, velocity). Idempotent: linking the same step to
  // the same run and diameter again is a no-op; linking it to a different one throws StoreError
  // (a resumed bisection must replay the same steps).
  void link_run(std::int64_t campaign_id, double velocity_km_s, int sequence, double diameter_mm, std::int64_t run_id);
  std::vector<CampaignRun> runs_of(std::int64_t campaign_id, double velocity_km_s);  // by sequence

  // Mesh check (campaign_mesh_checks): records the run of one bracket end of (campaign, velocity)
  // at the finer mesh, replacing what that end had (a bracket end is one diameter per search).
  void link_mesh_check_run(const MeshCheckLink& link);
  std::vector<MeshCheckRun> mesh_checks_of(std::int64_t campaign_id, double velocity_km_s);  // no_fail first

  // Transition scan (campaign_scan_runs): records the run of one grid diameter of (campaign,
  // velocity). Idempotent like link_run: the same diameter and run again is a no-op; the same
  // diameter with another run throws StoreError (one diameter is one scene, so one key).
  void link_scan_run(std::int64_t campaign_id, double velocity_km_s, double diameter_mm, std::int64_t run_id);
  std::vector<ScanRun> scan_runs_of(std::int64_t campaign_id, double velocity_km_s);  // by diameter

  // Work queue.
  std::int64_t enqueue(WorkKind kind, std::int64_t ref_id);
  // Atomically claims the oldest queued item for worker: no two connections get the same item.
  std::optional<WorkItem> claim_next(const std::string& worker);
  std::optional<WorkItem> get_work(std::int64_t id);
  // A worker still on an item says so, so requeue_stale leaves it alone.
  void heartbeat(std::int64_t id);
  // Ends an item: state is done or cancelled (a queued item may be cancelled before any claim).
  void finish(std::int64_t id, WorkState state = WorkState::done);
  // Returns to the queue every running item not updated for older_than (its worker was killed);
  // returns how many. A server starting alone on the file may pass 0 to requeue them all.
  int requeue_stale(std::chrono::seconds older_than);
  QueueCounts queue_counts();

  // Queueing by what the work is for, each one transaction, so concurrent submissions of the same
  // work queue it once.
  // Puts the campaign on the queue unless it is done or already has a queued or running item, and
  // returns its state afterwards (a cancelled or failed campaign goes back to queued: it resumes).
  // Throws StoreError when no campaign has this id.
  CampaignState queue_campaign(std::int64_t campaign_id);
  // The request for this key (the scene and the solver build), or a new one with this input (see
  // RunSubmission).
  RunSubmission submit_run_request(const std::string& key, const nlohmann::json& input);
  // Cancels the queued (not yet claimed) item of this campaign or run request and marks the
  // campaign or request cancelled; false when it had no queued item (running ones are stopped by
  // their worker, which then finishes them).
  bool cancel_queued(WorkKind kind, std::int64_t ref_id);

  // Run requests.
  std::optional<RunRequest> get_run_request(std::int64_t id);
  // Throws StoreError when no request has this id.
  void set_run_request_state(std::int64_t id, CampaignState state, std::optional<std::int64_t> run_id = {},
                             const std::string& error = "");

 private:
  // Inserts a queued campaign row; the caller holds mutex_ and a transaction.
  std::int64_t insert_campaign(const std::string& name, const nlohmann::json& spec);
  std::mutex mutex_;
  Database db_;
};

}  // namespace hvi
