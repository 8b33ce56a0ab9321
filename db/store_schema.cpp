#include "run_store.hpp"

// Opening a store: the schema, created when absent and migrated from older versions.
namespace hvi {
namespace {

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

// Version 3 adds the mesh check (hvi campaign --mesh-check; a v2 file gains it on open): per
// campaign velocity, each bracket end rerun at the next finer shield mesh and the run behind it.
// Not a bisection step (campaign_runs), so a resumed search never replays it as evidence.
constexpr std::string_view schema_v3 = R"sql(
CREATE TABLE IF NOT EXISTS campaign_mesh_checks (
  campaign_id    INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  velocity_km_s  REAL NOT NULL,
  bracket_end    TEXT NOT NULL CHECK (bracket_end IN ('no_fail', 'fail')),
  diameter_mm    REAL NOT NULL,
  shield_mesh_mm REAL NOT NULL,
  run_id         INTEGER NOT NULL REFERENCES runs(id),
  PRIMARY KEY (campaign_id, velocity_km_s, bracket_end)
);
CREATE INDEX IF NOT EXISTS campaign_mesh_checks_by_run ON campaign_mesh_checks(run_id);
)sql";

// Version 4 adds the transition scan (the campaign's "transition_scan"; a v3 file gains it on
// open): per campaign velocity, the runs of the diameter grid laid around its d_c once the search
// has ended. Like the mesh check it is not a bisection step, so a resumed search never replays it.
constexpr std::string_view schema_v4 = R"sql(
CREATE TABLE IF NOT EXISTS campaign_scan_runs (
  campaign_id    INTEGER NOT NULL REFERENCES campaigns(id) ON DELETE CASCADE,
  velocity_km_s  REAL NOT NULL,
  diameter_mm    REAL NOT NULL,
  run_id         INTEGER NOT NULL REFERENCES runs(id),
  PRIMARY KEY (campaign_id, velocity_km_s, diameter_mm)
);
CREATE INDEX IF NOT EXISTS campaign_scan_runs_by_run ON campaign_scan_runs(run_id);
)sql";

// SQLite's structural check of every page of every table and index (not the slower cross-check of
// indexes against their tables that integrity_check adds): a page overwritten with anything else
// shows as a malformed b-tree. A store that fails it is refused rather than read or extended.
void refuse_if_damaged(Database& db) {
  const std::string advice = "; nothing was read or written: restore it from a copy or move it aside";
  std::string problems;
  try {
    Statement check(db, "PRAGMA quick_check(5)");  // at most 5 problems are listed
    while (check.step()) {
      std::string row = check.column_text(0);
      if (row == "ok") continue;
      // One line of plain text: SQLite's report spans lines, and a damaged page may lend it bytes.
      for (char& c : row)
        if (c < ' ' || c > '~') c = ' ';
      problems += (problems.empty() ? "" : "; ") + row;
    }
  } catch (const StoreDamaged& e) {  // too damaged to check: not a database, or a malformed page
    throw StoreDamaged(std::string(e.what()) + " (the store is damaged or is no database)" + advice);
  }
  if (!problems.empty())
    throw StoreDamaged(db.path() + ": the store is damaged (PRAGMA quick_check: " + problems + ")" + advice);
}

}  // namespace

RunStore::RunStore(const std::string& path, std::chrono::milliseconds busy_timeout, OpenMode mode)
    : db_(path, busy_timeout, mode) {
  refuse_if_damaged(db_);
  if (mode == OpenMode::read_only) {
    Statement version(db_, "PRAGMA user_version");
    const std::int64_t found = version.step() ? version.column_int(0) : 0;
    if (found != schema_version)
      throw StoreError(path + ": " +
                       (found == 0 ? std::string("not an hvi store (it has no schema)")
                                   : "database schema version " + std::to_string(found) + ", this hvi reads " +
                                         std::to_string(schema_version) +
                                         (found < schema_version ? " (a command that writes, hvi campaign or hvi "
                                                                   "serve, migrates it)"
                                                                 : "")));
    return;
  }
  db_.exec_script("PRAGMA foreign_keys = ON; PRAGMA synchronous = FULL;");
  {
    Statement journal(db_, "PRAGMA journal_mode = WAL");
    const std::string mode_name = journal.step() ? journal.column_text(0) : "";
    if (mode_name != "wal" && mode_name != "memory")  // an in-memory database has no journal file to share
      throw StoreError(path + ": cannot use the WAL journal (journal_mode is '" + mode_name + "')");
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
  if (found < 3) db_.exec_script(schema_v3);
  if (found < 4) db_.exec_script(schema_v4);
  if (found < schema_version) db_.exec_script("PRAGMA user_version = " + std::to_string(schema_version));
  tx.commit();
}

}  // namespace hvi
