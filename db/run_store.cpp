#include "run_store.hpp"

#include <array>
#include <utility>

#include "run_key.hpp"
#include "solver_build.hpp"

namespace hvi {
namespace {

using nlohmann::json;

// Version 1 of the schema. Timestamps are UTC text, ISO 8601 with milliseconds; JSON columns hold
// compact JSON text (NULL where the value is absent); states are checked against their enums.
constexpr std::string_view schema_v1 = R"sql(
CREATE TABLE IF NOT EXISTS campaigns (
  id          INTEGER PRIMARY KEY,
  name        TEXT NOT NULL,
  spec_json   TEXT NOT NULL,
  state       TEXT NOT NULL CHECK (state IN ('queued', 'running', 'done', 'cancelled', 'error')),
  error       TEXT,
  created_at  TEXT NOT NULL,
  updated_at  TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS campaign_velocities (
  campaign_id      INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  velocity_km_s    REAL NOT NULL,
  state            TEXT NOT NULL CHECK (state IN ('queued', 'running', 'done', 'cancelled', 'error')),
  d_c_mm           REAL,
  d_no_fail_mm     REAL,
  d_fail_mm        REAL,
  runs             INTEGER NOT NULL DEFAULT 0,
  empirical_d_c_mm REAL,
  anomalies_json   TEXT NOT NULL DEFAULT '[]',
  PRIMARY KEY (campaign_id, velocity_km_s)
);
CREATE TABLE IF NOT EXISTS runs (
  id                INTEGER PRIMARY KEY,
  input_hash        TEXT NOT NULL UNIQUE CHECK (length(input_hash) = 64),
  input_json        TEXT NOT NULL,
  solver_version    TEXT NOT NULL,
  status            TEXT NOT NULL CHECK (status IN ('ok', 'error')),
  error             TEXT,
  outcome           TEXT CHECK (outcome IN ('perforation', 'spall', 'no_failure', 'error')),
  evidence_json     TEXT,
  measurements_json TEXT,
  result_json       TEXT NOT NULL,
  wall_s            REAL NOT NULL,
  created_at        TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS campaign_runs (
  campaign_id   INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  velocity_km_s REAL NOT NULL,
  sequence      INTEGER NOT NULL,
  diameter_mm   REAL NOT NULL,
  run_id        INTEGER NOT NULL REFERENCES runs(id),
  PRIMARY KEY (campaign_id, velocity_km_s, sequence)
);
CREATE INDEX IF NOT EXISTS campaign_runs_by_run ON campaign_runs(run_id);
CREATE TABLE IF NOT EXISTS work_queue (
  id          INTEGER PRIMARY KEY,
  kind        TEXT NOT NULL CHECK (kind IN ('campaign', 'run')),
  ref_id      INTEGER NOT NULL,
  state       TEXT NOT NULL CHECK (state IN ('queued', 'running', 'done', 'cancelled')),
  claimed_by  TEXT,
  claimed_at  TEXT,
  updated_at  TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS work_queue_by_state ON work_queue(state, id);
)sql";

// Version 2 adds the server's single-run requests (a v1 file gains them on open). A request is
// found again by its scene's input hash; work_queue items are found by what they are for.
constexpr std::string_view schema_v2 = R"sql(
CREATE TABLE IF NOT EXISTS run_requests (
  id          INTEGER PRIMARY KEY,
  input_hash  TEXT NOT NULL CHECK (length(input_hash) = 64),
  input_json  TEXT NOT NULL,
  state       TEXT NOT NULL CHECK (state IN ('queued', 'running', 'done', 'cancelled', 'error')),
  run_id      INTEGER REFERENCES runs(id),
  error       TEXT,
  created_at  TEXT NOT NULL,
  updated_at  TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS run_requests_by_hash ON run_requests(input_hash, state);
CREATE INDEX IF NOT EXISTS work_queue_by_ref ON work_queue(kind, ref_id, state);
)sql";

// The current time as stored, evaluated by SQLite so every connection uses one clock and format.
#define HVI_NOW "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"

constexpr std::array<std::pair<CampaignState, std::string_view>, 5> campaign_state_names = {{
    {CampaignState::queued, "queued"},
    {CampaignState::running, "running"},
    {CampaignState::done, "done"},
    {CampaignState::cancelled, "cancelled"},
    {CampaignState::error, "error"},
}};
constexpr std::array<std::pair<WorkState, std::string_view>, 4> work_state_names = {{
    {WorkState::queued, "queued"},
    {WorkState::running, "running"},
    {WorkState::done, "done"},
    {WorkState::cancelled, "cancelled"},
}};
constexpr std::array<std::pair<WorkKind, std::string_view>, 2> work_kind_names = {{
    {WorkKind::campaign, "campaign"},
    {WorkKind::run, "run"},
}};

template <typename Enum, std::size_t N>
std::string name_of(const std::array<std::pair<Enum, std::string_view>, N>& names, Enum value) {
  for (const auto& [e, name] : names)
    if (e == value) return std::string(name);
  throw StoreError("unnamed enum value " + std::to_string(static_cast<int>(value)));
}

template <typename Enum, std::size_t N>
Enum parse_name(const std::array<std::pair<Enum, std::string_view>, N>& names, std::string_view text,
                std::string_view what) {
  for (const auto& [e, name] : names)
    if (name == text) return e;
  throw StoreError("unknown " + std::string(what) + " '" + std::string(text) + "'");
}

// Stored JSON text: replace invalid UTF-8 rather than fail, since error messages may carry bytes
// from file names.
std::string dump(const json& value) { return value.dump(-1, ' ', false, json::error_handler_t::replace); }

// A JSON column read back; NULL is json null.
json parse_column(const Statement& row, int column, std::string_view what) {
  if (row.is_null(column)) return nullptr;
  try {
    return json::parse(row.column_text(column));
  } catch (const json::parse_error& e) {
    throw StoreError("stored " + std::string(what) + " is not JSON: " + e.what());
  }
}

// NULL for "", so absent text reads as absent in SQL too.
void bind_text_or_null(Statement& statement, int index, const std::string& text) {
  if (text.empty()) statement.bind(index, nullptr);
  else statement.bind(index, text);
}

void bind_json_or_null(Statement& statement, int index, const json& value) {
  if (value.is_null()) statement.bind(index, nullptr);
  else statement.bind(index, dump(value));
}

constexpr std::string_view run_columns =
    "id, input_hash, input_json, solver_version, status, error, outcome, evidence_json, "
    "measurements_json, result_json, wall_s, created_at";

// Reads a row selected with run_columns starting at column `first`.
StoredRun read_run(const Statement& row, int first = 0) {
  StoredRun run;
  run.id = row.column_int(first + 0);
  run.input_hash = row.column_text(first + 1);
  run.input = parse_column(row, first + 2, "runs.input_json");
  run.solver_version = row.column_text(first + 3);
  run.status = row.column_text(first + 4);
  run.error = row.column_text(first + 5);
  run.outcome = row.column_text(first + 6);
  run.evidence = parse_column(row, first + 7, "runs.evidence_json");
  run.measurements = parse_column(row, first + 8, "runs.measurements_json");
  run.result = parse_column(row, first + 9, "runs.result_json");
  run.wall_s = row.column_double(first + 10);
  run.created_at = row.column_text(first + 11);
  return run;
}

constexpr std::string_view campaign_columns = "id, name, spec_json, state, error, created_at, updated_at";

Campaign read_campaign(const Statement& row) {
  Campaign c;
  c.id = row.column_int(0);
  c.name = row.column_text(1);
  c.spec = parse_column(row, 2, "campaigns.spec_json");
  c.state = parse_campaign_state(row.column_text(3));
  c.error = row.column_text(4);
  c.created_at = row.column_text(5);
  c.updated_at = row.column_text(6);
  return c;
}

constexpr std::string_view run_request_columns =
    "id, input_hash, input_json, state, run_id, error, created_at, updated_at";

RunRequest read_run_request(const Statement& row) {
  RunRequest r;
  r.id = row.column_int(0);
  r.input_hash = row.column_text(1);
  r.input = parse_column(row, 2, "run_requests.input_json");
  r.state = parse_campaign_state(row.column_text(3));
  if (!row.is_null(4)) r.run_id = row.column_int(4);
  r.error = row.column_text(5);
  r.created_at = row.column_text(6);
  r.updated_at = row.column_text(7);
  return r;
}

constexpr std::string_view work_columns = "id, kind, ref_id, state, claimed_by, claimed_at, updated_at";

WorkItem read_work(const Statement& row) {
  WorkItem w;
  w.id = row.column_int(0);
  w.kind = parse_work_kind(row.column_text(1));
  w.ref_id = row.column_int(2);
  w.state = parse_work_state(row.column_text(3));
  w.claimed_by = row.column_text(4);
  w.claimed_at = row.column_text(5);
  w.updated_at = row.column_text(6);
  return w;
}

std::string sql(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (const std::string_view part : parts) out += part;
  return out;
}

}  // namespace

std::string to_string(CampaignState state) { return name_of(campaign_state_names, state); }
std::string to_string(WorkState state) { return name_of(work_state_names, state); }
std::string to_string(WorkKind kind) { return name_of(work_kind_names, kind); }
CampaignState parse_campaign_state(std::string_view text) {
  return parse_name(campaign_state_names, text, "campaign state");
}
WorkState parse_work_state(std::string_view text) { return parse_name(work_state_names, text, "work state"); }
WorkKind parse_work_kind(std::string_view text) { return parse_name(work_kind_names, text, "work kind"); }

NewRun new_run_from_json(const json& resolved_input, const json& run_json, std::string solver_version) {
  NewRun run;
  run.input = resolved_input;
  run.solver_version = std::move(solver_version);
  run.result = run_json;
  if (const auto it = run_json.find("status"); it != run_json.end() && it->is_string()) run.status = *it;
  if (const auto it = run_json.find("error"); it != run_json.end() && it->is_string()) run.error = *it;
  if (const auto it = run_json.find("outcome"); it != run_json.end() && it->is_string()) run.outcome = *it;
  if (const auto it = run_json.find("evidence"); it != run_json.end()) run.evidence = *it;
  if (const auto it = run_json.find("measurements"); it != run_json.end()) run.measurements = *it;
  if (const auto it = run_json.find("wall_s"); it != run_json.end() && it->is_number()) run.wall_s = *it;
  return run;
}

RunStore::RunStore(const std::string& path, std::chrono::milliseconds busy_timeout) : db_(path, busy_timeout) {
  db_.exec_script("PRAGMA foreign_keys = ON; PRAGMA synchronous = FULL;");
  {
    Statement journal(db_, "PRAGMA journal_mode = WAL");
    const std::string mode = journal.step() ? journal.column_text(0) : "";
    if (mode != "wal" && mode != "memory")  // an in-memory database has no journal file to share
      throw StoreError(path + ": cannot use the WAL journal (journal_mode is '" + mode + "')");
  }
  // Under the write lock, so two processes opening a new file create the schema once.
  Transaction tx(db_);
  Statement version(db_, "PRAGMA user_version");
  const std::int64_t found = version.step() ? version.column_int(0) : 0;
  if (found > schema_version)
    throw StoreError(path + ": database schema version " + std::to_string(found) +
                     " is newer than this hvi understands (" + std::to_string(schema_version) + ")");
  if (found < 1) db_.exec_script(schema_v1);
  if (found < 2) db_.exec_script(schema_v2);
  if (found < schema_version) db_.exec_script("PRAGMA user_version = " + std::to_string(schema_version));
  tx.commit();
}

std::optional<StoredRun> RunStore::find_run(const std::string& key) {
  std::lock_guard lock(mutex_);
  Statement select(db_, sql({"SELECT ", run_columns, " FROM runs WHERE input_hash = ?1"}));
  select.bind(1, key);
  if (!select.step()) return std::nullopt;
  return read_run(select);
}

std::optional<StoredRun> RunStore::get_run(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Statement select(db_, sql({"SELECT ", run_columns, " FROM runs WHERE id = ?1"}));
  select.bind(1, id);
  if (!select.step()) return std::nullopt;
  return read_run(select);
}

StoredRun RunStore::put_run(const NewRun& run) {
  std::lock_guard lock(mutex_);
  const std::string hash = run_key(run.input, run.solver_version);
  Transaction tx(db_);
  Statement insert(db_,
                   "INSERT INTO runs (input_hash, input_json, solver_version, status, error, outcome, "
                   "evidence_json, measurements_json, result_json, wall_s, created_at) "
                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, " HVI_NOW ") "
                   "ON CONFLICT (input_hash) DO NOTHING");
  insert.bind(1, hash).bind(2, canonical_json(run.input)).bind(3, run.solver_version).bind(4, run.status);
  bind_text_or_null(insert, 5, run.error);
  bind_text_or_null(insert, 6, run.outcome);
  bind_json_or_null(insert, 7, run.evidence);
  bind_json_or_null(insert, 8, run.measurements);
  insert.bind(9, dump(run.result)).bind(10, run.wall_s);
  insert.run();
  Statement select(db_, sql({"SELECT ", run_columns, " FROM runs WHERE input_hash = ?1"}));
  select.bind(1, hash);
  if (!select.step()) throw StoreError(db_.path() + ": run " + hash + " vanished while being stored");
  StoredRun stored = read_run(select);
  tx.commit();
  return stored;
}

std::vector<std::string> RunStore::solver_builds_of(std::int64_t campaign_id) {
  std::lock_guard lock(mutex_);
  Statement select(db_,
                   "SELECT DISTINCT r.solver_version FROM campaign_runs c JOIN runs r ON r.id = c.run_id "
                   "WHERE c.campaign_id = ?1 ORDER BY r.solver_version");
  select.bind(1, campaign_id);
  std::vector<std::string> builds;
  while (select.step()) builds.push_back(select.column_text(0));
  return builds;
}

std::int64_t RunStore::insert_campaign(const std::string& name, const json& spec) {
  Statement insert(db_,
                   "INSERT INTO campaigns (name, spec_json, state, created_at, updated_at) "
                   "VALUES (?1, ?2, 'queued', " HVI_NOW ", " HVI_NOW ")");
  insert.bind(1, name).bind(2, dump(spec)).run();
  return db_.last_insert_rowid();
}

std::int64_t RunStore::create_campaign(const std::string& name, const json& spec) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  const std::int64_t id = insert_campaign(name, spec);
  tx.commit();
  return id;
}

std::int64_t RunStore::find_or_create_campaign(const std::string& name, const json& spec,
                                               const std::string& solver_build) {
  std::lock_guard lock(mutex_);
  const std::string hash = input_hash(spec);
  Transaction tx(db_);  // BEGIN IMMEDIATE: the write lock is held from the search to the insert
  Statement select(db_, "SELECT id, spec_json FROM campaigns ORDER BY id");
  while (select.step()) {
    if (input_hash(json::parse(select.column_text(1))) != hash) continue;
    const std::int64_t id = select.column_int(0);
    Statement other(db_,
                    "SELECT 1 FROM campaign_runs c JOIN runs r ON r.id = c.run_id "
                    "WHERE c.campaign_id = ?1 AND r.solver_version <> ?2 LIMIT 1");
    other.bind(1, id).bind(2, solver_build);
    if (other.step()) continue;  // another build made some of its steps
    tx.commit();
    return id;
  }
  const std::int64_t id = insert_campaign(name, spec);
  tx.commit();
  return id;
}

std::optional<Campaign> RunStore::get_campaign(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Statement select(db_, sql({"SELECT ", campaign_columns, " FROM campaigns WHERE id = ?1"}));
  select.bind(1, id);
  if (!select.step()) return std::nullopt;
  return read_campaign(select);
}

std::vector<Campaign> RunStore::list_campaigns() {
  std::lock_guard lock(mutex_);
  Statement select(db_, sql({"SELECT ", campaign_columns, " FROM campaigns ORDER BY id"}));
  std::vector<Campaign> out;
  while (select.step()) out.push_back(read_campaign(select));
  return out;
}

void RunStore::set_campaign_state(std::int64_t id, CampaignState state, const std::string& error) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement update(db_, "UPDATE campaigns SET state = ?2, error = ?3, updated_at = " HVI_NOW " WHERE id = ?1");
  update.bind(1, id).bind(2, to_string(state));
  bind_text_or_null(update, 3, error);
  update.run();
  if (db_.changes() == 0) throw StoreError(db_.path() + ": no campaign " + std::to_string(id));
  tx.commit();
}

void RunStore::upsert_velocity(const VelocityResult& r) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement upsert(db_,
                   "INSERT INTO campaign_velocities (campaign_id, velocity_km_s, state, d_c_mm, d_no_fail_mm, "
                   "d_fail_mm, runs, empirical_d_c_mm, anomalies_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9) "
                   "ON CONFLICT (campaign_id, velocity_km_s) DO UPDATE SET state = excluded.state, "
                   "d_c_mm = excluded.d_c_mm, d_no_fail_mm = excluded.d_no_fail_mm, "
                   "d_fail_mm = excluded.d_fail_mm, runs = excluded.runs, "
                   "empirical_d_c_mm = excluded.empirical_d_c_mm, anomalies_json = excluded.anomalies_json");
  upsert.bind(1, r.campaign_id).bind(2, r.velocity_km_s).bind(3, to_string(r.state));
  upsert.bind(4, r.d_c_mm).bind(5, r.d_no_fail_mm).bind(6, r.d_fail_mm).bind(7, r.runs);
  upsert.bind(8, r.empirical_d_c_mm).bind(9, dump(r.anomalies.is_null() ? json::array() : r.anomalies));
  upsert.run();
  tx.commit();
}

std::vector<VelocityResult> RunStore::velocities_of(std::int64_t campaign_id) {
  std::lock_guard lock(mutex_);
  Statement select(db_,
                   "SELECT campaign_id, velocity_km_s, state, d_c_mm, d_no_fail_mm, d_fail_mm, runs, "
                   "empirical_d_c_mm, anomalies_json FROM campaign_velocities WHERE campaign_id = ?1 "
                   "ORDER BY velocity_km_s");
  select.bind(1, campaign_id);
  std::vector<VelocityResult> out;
  while (select.step()) {
    VelocityResult r;
    r.campaign_id = select.column_int(0);
    r.velocity_km_s = select.column_double(1);
    r.state = parse_campaign_state(select.column_text(2));
    r.d_c_mm = select.column_optional_double(3);
    r.d_no_fail_mm = select.column_optional_double(4);
    r.d_fail_mm = select.column_optional_double(5);
    r.runs = static_cast<int>(select.column_int(6));
    r.empirical_d_c_mm = select.column_optional_double(7);
    r.anomalies = parse_column(select, 8, "campaign_velocities.anomalies_json");
    out.push_back(std::move(r));
  }
  return out;
}

void RunStore::link_run(std::int64_t campaign_id, double velocity_km_s, int sequence, double diameter_mm,
                        std::int64_t run_id) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement insert(db_,
                   "INSERT INTO campaign_runs (campaign_id, velocity_km_s, sequence, diameter_mm, run_id) "
                   "VALUES (?1, ?2, ?3, ?4, ?5) ON CONFLICT (campaign_id, velocity_km_s, sequence) DO NOTHING");
  insert.bind(1, campaign_id).bind(2, velocity_km_s).bind(3, sequence).bind(4, diameter_mm).bind(5, run_id);
  insert.run();
  Statement stored(db_,
                   "SELECT diameter_mm, run_id FROM campaign_runs "
                   "WHERE campaign_id = ?1 AND velocity_km_s = ?2 AND sequence = ?3");
  stored.bind(1, campaign_id).bind(2, velocity_km_s).bind(3, sequence);
  if (!stored.step() || stored.column_double(0) != diameter_mm || stored.column_int(1) != run_id)
    throw StoreError(db_.path() + ": campaign " + std::to_string(campaign_id) + " step " +
                     std::to_string(sequence) + " at " + std::to_string(velocity_km_s) +
                     " km/s is already linked to another run or diameter");
  tx.commit();
}

std::vector<CampaignRun> RunStore::runs_of(std::int64_t campaign_id, double velocity_km_s) {
  std::lock_guard lock(mutex_);
  // campaign_runs and runs share no column name, so run_columns need no table prefix here.
  Statement select(db_, sql({"SELECT sequence, diameter_mm, ", run_columns,
                             " FROM campaign_runs JOIN runs ON runs.id = campaign_runs.run_id "
                             "WHERE campaign_id = ?1 AND velocity_km_s = ?2 ORDER BY sequence"}));
  select.bind(1, campaign_id).bind(2, velocity_km_s);
  std::vector<CampaignRun> out;
  while (select.step()) {
    CampaignRun step;
    step.sequence = static_cast<int>(select.column_int(0));
    step.diameter_mm = select.column_double(1);
    step.run = read_run(select, 2);
    out.push_back(std::move(step));
  }
  return out;
}

std::int64_t RunStore::enqueue(WorkKind kind, std::int64_t ref_id) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement insert(db_, "INSERT INTO work_queue (kind, ref_id, state, updated_at) VALUES (?1, ?2, 'queued', " HVI_NOW ")");
  insert.bind(1, to_string(kind)).bind(2, ref_id).run();
  const std::int64_t id = db_.last_insert_rowid();
  tx.commit();
  return id;
}

std::optional<WorkItem> RunStore::claim_next(const std::string& worker) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);  // BEGIN IMMEDIATE: the select and the update see no other writer between them
  Statement claim(db_, sql({"UPDATE work_queue SET state = 'running', claimed_by = ?1, claimed_at = " HVI_NOW
                            ", updated_at = " HVI_NOW " WHERE id = (SELECT id FROM work_queue "
                            "WHERE state = 'queued' ORDER BY id LIMIT 1) RETURNING ",
                            work_columns}));
  claim.bind(1, worker);
  std::optional<WorkItem> item;
  // Stepped to SQLITE_DONE: a RETURNING statement completes only then (and at most one row comes).
  while (claim.step())
    if (!item) item = read_work(claim);
  tx.commit();
  return item;
}

std::optional<WorkItem> RunStore::get_work(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Statement select(db_, sql({"SELECT ", work_columns, " FROM work_queue WHERE id = ?1"}));
  select.bind(1, id);
  if (!select.step()) return std::nullopt;
  return read_work(select);
}

void RunStore::heartbeat(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement update(db_, "UPDATE work_queue SET updated_at = " HVI_NOW " WHERE id = ?1 AND state = 'running'");
  update.bind(1, id).run();
  tx.commit();
}

void RunStore::finish(std::int64_t id, WorkState state) {
  if (state != WorkState::done && state != WorkState::cancelled)
    throw StoreError("finish: a work item ends done or cancelled, not " + to_string(state));
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement update(db_, "UPDATE work_queue SET state = ?2, updated_at = " HVI_NOW " WHERE id = ?1");
  update.bind(1, id).bind(2, to_string(state)).run();
  if (db_.changes() == 0) throw StoreError(db_.path() + ": no work item " + std::to_string(id));
  tx.commit();
}

int RunStore::requeue_stale(std::chrono::seconds older_than) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement update(db_,
                   "UPDATE work_queue SET state = 'queued', claimed_by = NULL, claimed_at = NULL, "
                   "updated_at = " HVI_NOW " WHERE state = 'running' "
                   "AND julianday(updated_at) <= julianday('now') - ?1 / 86400.0");
  update.bind(1, static_cast<double>(older_than.count())).run();
  const int requeued = db_.changes();
  tx.commit();
  return requeued;
}

QueueCounts RunStore::queue_counts() {
  std::lock_guard lock(mutex_);
  Statement select(db_, "SELECT state, count(*) FROM work_queue GROUP BY state");
  QueueCounts counts;
  while (select.step()) {
    const int n = static_cast<int>(select.column_int(1));
    switch (parse_work_state(select.column_text(0))) {
      case WorkState::queued: counts.queued = n; break;
      case WorkState::running: counts.running = n; break;
      case WorkState::done: counts.done = n; break;
      case WorkState::cancelled: counts.cancelled = n; break;
    }
  }
  return counts;
}

CampaignState RunStore::queue_campaign(std::int64_t campaign_id) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement campaign(db_, "SELECT state FROM campaigns WHERE id = ?1");
  campaign.bind(1, campaign_id);
  if (!campaign.step()) throw StoreError(db_.path() + ": no campaign " + std::to_string(campaign_id));
  const CampaignState state = parse_campaign_state(campaign.column_text(0));
  if (state == CampaignState::done) return state;  // rolled back: nothing was written
  Statement active(db_,
                   "SELECT state FROM work_queue WHERE kind = 'campaign' AND ref_id = ?1 "
                   "AND state IN ('queued', 'running') ORDER BY id LIMIT 1");
  active.bind(1, campaign_id);
  if (active.step())
    return parse_work_state(active.column_text(0)) == WorkState::running ? CampaignState::running
                                                                        : CampaignState::queued;
  Statement insert(db_, "INSERT INTO work_queue (kind, ref_id, state, updated_at) VALUES ('campaign', ?1, 'queued', " HVI_NOW ")");
  insert.bind(1, campaign_id).run();
  Statement update(db_, "UPDATE campaigns SET state = 'queued', error = NULL, updated_at = " HVI_NOW " WHERE id = ?1");
  update.bind(1, campaign_id).run();
  tx.commit();
  return CampaignState::queued;
}

RunSubmission RunStore::submit_run_request(const json& resolved_scene) {
  std::lock_guard lock(mutex_);
  const std::string hash = run_key(resolved_scene, solver_build());
  Transaction tx(db_);
  RunSubmission out;
  Statement existing(db_, sql({"SELECT ", run_request_columns, " FROM run_requests WHERE input_hash = ?1 "
                               "AND state IN ('queued', 'running', 'done') ORDER BY id LIMIT 1"}));
  existing.bind(1, hash);
  if (existing.step()) {
    out.request = read_run_request(existing);
    out.existing = true;
    return out;  // rolled back: nothing was written
  }
  Statement stored(db_, "SELECT id FROM runs WHERE input_hash = ?1");
  stored.bind(1, hash);
  const bool ran = stored.step();
  Statement insert(db_,
                   "INSERT INTO run_requests (input_hash, input_json, state, run_id, created_at, updated_at) "
                   "VALUES (?1, ?2, ?3, ?4, " HVI_NOW ", " HVI_NOW ")");
  insert.bind(1, hash).bind(2, canonical_json(resolved_scene)).bind(3, ran ? "done" : "queued");
  if (ran) insert.bind(4, stored.column_int(0));
  else insert.bind(4, nullptr);
  insert.run();
  const std::int64_t id = db_.last_insert_rowid();
  if (!ran) {
    Statement enqueue(db_, "INSERT INTO work_queue (kind, ref_id, state, updated_at) VALUES ('run', ?1, 'queued', " HVI_NOW ")");
    enqueue.bind(1, id).run();
  }
  Statement select(db_, sql({"SELECT ", run_request_columns, " FROM run_requests WHERE id = ?1"}));
  select.bind(1, id);
  if (!select.step()) throw StoreError(db_.path() + ": run request " + std::to_string(id) + " vanished while being stored");
  out.request = read_run_request(select);
  tx.commit();
  return out;
}

bool RunStore::cancel_queued(WorkKind kind, std::int64_t ref_id) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement cancel(db_,
                   "UPDATE work_queue SET state = 'cancelled', updated_at = " HVI_NOW
                   " WHERE kind = ?1 AND ref_id = ?2 AND state = 'queued'");
  cancel.bind(1, to_string(kind)).bind(2, ref_id).run();
  if (db_.changes() == 0) return false;
  Statement mark(db_, kind == WorkKind::campaign
                          ? "UPDATE campaigns SET state = 'cancelled', updated_at = " HVI_NOW " WHERE id = ?1"
                          : "UPDATE run_requests SET state = 'cancelled', updated_at = " HVI_NOW " WHERE id = ?1");
  mark.bind(1, ref_id).run();
  tx.commit();
  return true;
}

std::optional<RunRequest> RunStore::get_run_request(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Statement select(db_, sql({"SELECT ", run_request_columns, " FROM run_requests WHERE id = ?1"}));
  select.bind(1, id);
  if (!select.step()) return std::nullopt;
  return read_run_request(select);
}

void RunStore::set_run_request_state(std::int64_t id, CampaignState state, std::optional<std::int64_t> run_id,
                                     const std::string& error) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement update(db_,
                   "UPDATE run_requests SET state = ?2, run_id = coalesce(?3, run_id), error = ?4, "
                   "updated_at = " HVI_NOW " WHERE id = ?1");
  update.bind(1, id).bind(2, to_string(state));
  if (run_id) update.bind(3, *run_id);
  else update.bind(3, nullptr);
  bind_text_or_null(update, 4, error);
  update.run();
  if (db_.changes() == 0) throw StoreError(db_.path() + ": no run request " + std::to_string(id));
  tx.commit();
}

}  // namespace hvi
