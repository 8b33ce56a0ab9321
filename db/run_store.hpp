#pragma once
// The SQLite store of campaigns, runs and their results (SPEC §6, §7): one file (default hvi.db),
// shared by `hvi campaign`, `hvi ble` and `hvi serve`, each process with its own connection.
//
// - A run is keyed by run_key(resolved input, solver build) (run_key.hpp: the scene, the material
//   files it names, the solver that ran it), kept in the column input_hash; put_run is
//   insert-or-get, so a run whose key is stored is reused, never duplicated, even when two
//   processes race to store it. A run made by another solver build, or with other material data,
//   has another key: it stays in the store but is never reused.
// - Every write is one transaction (WAL journal): a process killed at any moment (kill -9) leaves
//   either the whole write or none of it, and the next open recovers the file.
// - campaign_runs records each bisection step of a campaign velocity by its sequence number, so a
//   resumed campaign replays its stored steps and continues from the first missing one.
// - work_queue is the server's queue: claim_next hands one queued item to one worker, and
//   requeue_stale returns the items of workers that died to the queue.
// - run_requests holds the server's single-run requests (POST /api/runs): `runs` only holds
//   finished runs, so a request waits here, by its input hash, until its run is stored.
//
// One RunStore is one connection; its methods are serialised by a mutex, so threads may share
// one, and separate RunStores (threads or processes) on one file are safe together.
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "input_hash.hpp"
#include "run_key.hpp"
#include "sqlite.hpp"

namespace hvi {

// A campaign's, one of its velocities' or a run request's state.
enum class CampaignState { queued, running, done, cancelled, error };
// A queue item's state; kind says what ref_id names.
enum class WorkState { queued, running, done, cancelled };
enum class WorkKind { campaign, run };

std::string to_string(CampaignState state);
std::string to_string(WorkState state);
std::string to_string(WorkKind kind);
// Throw StoreError naming the text when it is not one of the states/kinds above.
CampaignState parse_campaign_state(std::string_view text);
WorkState parse_work_state(std::string_view text);
WorkKind parse_work_kind(std::string_view text);

// What a finished run leaves, before it is stored. input is the resolved scene (every --set
// applied, defaults filled) whose hash identifies the run.
struct NewRun {
  nlohmann::json input;
  std::string solver_version;  // solver_build() of the binary that ran it (part of the run's key)
  std::string status = "ok";   // "ok" or "error" (SPEC §8)
  std::string error;           // message when status is "error"
  std::string outcome;         // perforation | spall | no_failure | error (SPEC §5); "" = none
  nlohmann::json evidence;     // why the classifier chose the outcome; null when none
  nlohmann::json measurements; // SPEC §8 measurements object; null when none
  nlohmann::json result;       // the whole `hvi run --json` document
  double wall_s = 0;
};

// Fills a NewRun from the `hvi run --json` document: status, error, outcome, evidence,
// measurements and wall_s are read from it where present.
NewRun new_run_from_json(const nlohmann::json& resolved_input, const nlohmann::json& run_json,
                         std::string solver_version);

struct StoredRun {
  std::int64_t id = 0;
  std::string input_hash;  // the run's key: run_key(input, solver_version)
  nlohmann::json input;
  std::string solver_version;
  std::string status;
  std::string error;
  std::string outcome;  // "" when the run has none
  nlohmann::json evidence;
  nlohmann::json measurements;
  nlohmann::json result;
  double wall_s = 0;
  std::string created_at;  // UTC, ISO 8601 with milliseconds ("2024-05-01T12:00:00.000Z")
};

struct Campaign {
  std::int64_t id = 0;
  std::string name;
  nlohmann::json spec;  // the campaign document as submitted (resolved)
  CampaignState state = CampaignState::queued;
  std::string error;    // message when state is error
  std::string created_at;
  std::string updated_at;
};

// One velocity of a campaign's BLE curve: the bisection's current or final bracket.
struct VelocityResult {
  std::int64_t campaign_id = 0;
  double velocity_km_s = 0;
  CampaignState state = CampaignState::queued;
  std::optional<double> d_c_mm;
  std::optional<double> d_no_fail_mm;  // largest diameter seen not to fail
  std::optional<double> d_fail_mm;     // smallest diameter seen to fail
  int runs = 0;
  std::optional<double> empirical_d_c_mm;  // Christiansen curve at this velocity
  nlohmann::json anomalies = nlohmann::json::array();  // e.g. non-monotonic outcomes in d
};

// One bisection step of a campaign velocity and the run behind it.
struct CampaignRun {
  int sequence = 0;
  double diameter_mm = 0;
  StoredRun run;
};

struct WorkItem {
  std::int64_t id = 0;
  WorkKind kind = WorkKind::campaign;
  std::int64_t ref_id = 0;  // campaigns.id or run_requests.id, by kind
  WorkState state = WorkState::queued;
  std::string claimed_by;   // worker name; "" when unclaimed
  std::string claimed_at;
  std::string updated_at;
};

// A request to run one scene (POST /api/runs). input is the scene as submitted (the resolved
// input); run_id names the stored run once there is one.
struct RunRequest {
  std::int64_t id = 0;
  std::string input_hash;  // run_key(input, solver_build()) when it was submitted
  nlohmann::json input;
  CampaignState state = CampaignState::queued;  // queued, running, done, cancelled or error
  std::optional<std::int64_t> run_id;
  std::string error;  // message when state is error
  std::string created_at;
  std::string updated_at;
};

// What submit_run_request did: found a request for the same scene (queued, running or done) and
// returned it, or made a new one (already done when the run was stored, else queued with its
// work item).
struct RunSubmission {
  RunRequest request;
  bool existing = false;
};

// How many work items are in each state (the server's health report).
struct QueueCounts {
  int queued = 0, running = 0, done = 0, cancelled = 0;
};

class RunStore {
 public:
  // PRAGMA user_version of the file this code writes. 2 added run_requests (a v1 file is migrated
  // on open: the new table and indexes are created, nothing else changes).
  static constexpr int schema_version = 2;

  // Opens or creates the file, in WAL mode with foreign keys on; creates the schema when absent
  // (idempotent, safe against a concurrent opener). Throws StoreError when the file is not a
  // database or carries a newer schema than this binary knows.
  explicit RunStore(const std::string& path = "hvi.db",
                    std::chrono::milliseconds busy_timeout = std::chrono::seconds(30));

  const std::string& path() const { return db_.path(); }

  // Runs. find_run takes a key (run_key.hpp); put_run keys the run by run_key(input, solver_version).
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
  void link_run(std::int64_t campaign_id, double velocity_km_s, int sequence, double diameter_mm,
                std::int64_t run_id);
  std::vector<CampaignRun> runs_of(std::int64_t campaign_id, double velocity_km_s);  // by sequence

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
  // The request for this scene and this solver build, or a new one (see RunSubmission).
  RunSubmission submit_run_request(const nlohmann::json& resolved_scene);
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
