// The run store (SPEC §6): SHA-256 and the canonical input hash, schema creation, run reuse by
// hash (also under concurrent writers), campaign bookkeeping, the work queue, and crash safety of
// a process killed with SIGKILL mid-write.
#include <fcntl.h>
#include <grp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <latch>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "campaign_spec.hpp"
#include "input_hash.hpp"
#include "run_store.hpp"
#include "sha256.hpp"

namespace hvi {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace std::chrono_literals;

// A fresh database path per test, removed (with its -wal and -shm files) afterwards.
class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("hvi_store_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "hvi.db").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Counts rows through a separate raw connection, as another process would see them.
  std::int64_t count(const std::string& table) {
    Database db(path_, 5s);
    Statement select(db, "SELECT count(*) FROM " + table);  // table names are the test's constants
    EXPECT_TRUE(select.step());
    return select.column_int(0);
  }

  fs::path dir_;
  std::string path_;
};

json scene_input(int i) {
  return {{"name", "whipple"},
          {"projectile", {{"diameter_mm", 1.0 + 0.01 * i}, {"velocity_km_s", 6.5}}},
          {"target", {{"thickness_mm", 1}, {"material", "aa6061-t6"}}}};
}

// A key as the campaign layer makes one (campaign/run_key.hpp); the store only keeps it.
std::string key_of(const json& input, const std::string& solver_version) {
  return input_hash({{"scene", input}, {"solver", solver_version}});
}

NewRun new_run(const json& input, const std::string& solver_version) {
  NewRun run;
  run.input = input;
  run.solver_version = solver_version;
  run.key = key_of(input, solver_version);
  return run;
}

NewRun sample_run(int i) {
  NewRun run = new_run(scene_input(i), "0.1.0");
  run.outcome = "perforation";
  run.evidence = {{"rear_wall_hole_mm", 2.5}, {"fragments_behind_rear_face", 17}};
  run.measurements = {{"residual_velocity_pct", 41.5},
                      {"hole_diameter_mm", 2.5},
                      {"cloud_diameter_mm", nullptr},
                      {"converted_pct", 3.25},
                      {"converted_by_temperature_pct", 0.5}};
  run.result = {{"status", "ok"},
                {"outcome", "perforation"},
                {"measurements", run.measurements},
                {"energy_error", 0.004},
                {"stop_reason", "perforation"},
                {"steps", 1234},
                {"elements", 5000},
                {"particles", 321},
                {"wall_s", 12.5}};
  run.wall_s = 12.5;
  return run;
}

TEST(Sha256, Fips180Vectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // The 448-bit message: padding spills into a second block.
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqr"
                       "smnopqrstnopqrstu"),
            "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, IncrementalUpdatesMatchOneShot) {
  const std::string message(200, 'x');
  for (std::size_t split : {0, 1, 55, 56, 63, 64, 65, 128, 199}) {
    Sha256 hash;
    hash.update(std::string_view(message).substr(0, split));
    hash.update(std::string_view(message).substr(split));
    std::string hex;
    for (const auto byte : hash.digest()) {
      static constexpr char digits[] = "0123456789abcdef";
      hex += digits[byte >> 4];
      hex += digits[byte & 0xf];
    }
    EXPECT_EQ(hex, sha256_hex(message)) << "split at " << split;
  }
}

TEST(InputHash, IndependentOfKeyOrderAndNumberSpelling) {
  const json a = json::parse(R"({"b": 1, "a": {"d": [1, 2.5], "c": "x"}, "z": -0.0})");
  const json b = json::parse(R"({"a": {"c": "x", "d": [1.0, 2.5]}, "z": 0, "b": 1.0})");
  EXPECT_EQ(canonical_json(a), canonical_json(b));
  EXPECT_EQ(input_hash(a), input_hash(b));
  EXPECT_EQ(input_hash(a).size(), 64u);
  // Meaning changes change the hash: a value, an array's order, a key.
  EXPECT_NE(input_hash(a), input_hash(json::parse(R"({"b": 2, "a": {"d": [1, 2.5], "c": "x"}, "z": 0})")));
  EXPECT_NE(input_hash(a), input_hash(json::parse(R"({"b": 1, "a": {"d": [2.5, 1], "c": "x"}, "z": 0})")));
  EXPECT_NE(input_hash(a), input_hash(json::parse(R"({"b": 1, "a": {"d": [1, 2.5], "C": "x"}, "z": 0})")));
  EXPECT_NE(input_hash(json(1)), input_hash(json("1")));
}

TEST_F(StoreTest, SchemaCreationIsIdempotent) {
  std::int64_t id = 0;
  {
    RunStore store(path_);
    id = store.create_campaign("first", {{"velocities_km_s", {3, 7}}});
  }
  {
    RunStore again(path_);  // reopening must neither fail nor wipe what is there
    RunStore third(path_);  // nor may a second connection open at the same time
    ASSERT_TRUE(again.get_campaign(id));
    EXPECT_EQ(again.get_campaign(id)->name, "first");
    EXPECT_EQ(third.list_campaigns().size(), 1u);
  }
  Database db(path_, 5s);
  Statement version(db, "PRAGMA user_version");
  ASSERT_TRUE(version.step());
  EXPECT_EQ(version.column_int(0), RunStore::schema_version);
  Statement journal(db, "PRAGMA journal_mode");
  ASSERT_TRUE(journal.step());
  EXPECT_EQ(journal.column_text(0), "wal");
  for (const char* table : {"campaigns", "campaign_velocities", "runs", "campaign_runs", "campaign_mesh_checks",
                            "campaign_scan_runs", "work_queue"}) {
    Statement exists(db, "SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = ?1");
    exists.bind(1, table);
    ASSERT_TRUE(exists.step());
    EXPECT_EQ(exists.column_int(0), 1) << table;
  }
}

TEST_F(StoreTest, RefusesNewerSchemaAndNonDatabaseFiles) {
  { RunStore store(path_); }
  {
    Database db(path_, 5s);
    db.exec_script("PRAGMA user_version = 99");
  }
  EXPECT_THROW(RunStore{path_}, StoreError);

  const std::string junk = (dir_ / "junk.db").string();
  std::ofstream(junk) << "this is not an SQLite database, just some text long enough to have a header";
  EXPECT_THROW(RunStore{junk}, StoreError);
}

TEST_F(StoreTest, PutAndFindRoundTripEveryField) {
  RunStore store(path_);
  const NewRun run = sample_run(1);
  const std::string hash = key_of(run.input, run.solver_version);
  EXPECT_FALSE(store.find_run(hash));

  const StoredRun put = store.put_run(run);
  EXPECT_GT(put.id, 0);
  const std::optional<StoredRun> found = store.find_run(hash);
  ASSERT_TRUE(found);
  for (const StoredRun& r : {put, *found, *store.get_run(put.id)}) {
    EXPECT_EQ(r.id, put.id);
    EXPECT_EQ(r.input_hash, hash);
    EXPECT_EQ(key_of(r.input, r.solver_version), hash);
    EXPECT_EQ(canonical_json(r.input), canonical_json(run.input));
    EXPECT_EQ(r.solver_version, "0.1.0");
    EXPECT_EQ(r.status, "ok");
    EXPECT_EQ(r.error, "");
    EXPECT_EQ(r.outcome, "perforation");
    EXPECT_EQ(r.evidence, run.evidence);
    EXPECT_EQ(r.measurements, run.measurements);
    EXPECT_TRUE(r.measurements["cloud_diameter_mm"].is_null());  // an unmade measurement stays null
    EXPECT_EQ(r.result, run.result);
    EXPECT_DOUBLE_EQ(r.wall_s, 12.5);
    EXPECT_EQ(r.created_at.size(), std::string("2024-05-01T12:00:00.000Z").size()) << r.created_at;
  }
  EXPECT_FALSE(store.get_run(put.id + 1));

  // An error run keeps its message and no outcome.
  const json error_doc = {{"status", "error"}, {"error", "time step collapsed at 3.2 us"}, {"wall_s", 0.75}};
  NewRun error_run = new_run(scene_input(2), "0.1.0");
  error_run.status = "error";
  error_run.error = "time step collapsed at 3.2 us";
  error_run.result = error_doc;
  error_run.wall_s = 0.75;
  const StoredRun failed = store.put_run(error_run);
  EXPECT_EQ(failed.status, "error");
  EXPECT_EQ(failed.error, "time step collapsed at 3.2 us");
  EXPECT_EQ(failed.outcome, "");
  EXPECT_TRUE(failed.evidence.is_null());
  EXPECT_DOUBLE_EQ(failed.wall_s, 0.75);
  EXPECT_EQ(failed.result, error_doc);

  // The schema rejects what SPEC §5 and §8 do not name.
  NewRun bad = sample_run(3);
  bad.outcome = "perforated";
  EXPECT_THROW(store.put_run(bad), StoreError);
  EXPECT_FALSE(store.find_run(key_of(bad.input, bad.solver_version)));
}

// Processes racing to start the same campaign documents on one file get one campaign each.
TEST_F(StoreTest, RacingFindOrCreateCampaignMakesOneCampaignPerDocument) {
  { RunStore init(path_); }
  constexpr int threads = 4, documents = 10;
  std::vector<std::vector<std::int64_t>> ids(threads, std::vector<std::int64_t>(documents, 0));
  std::latch start(threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      RunStore store(path_);  // one connection each, as separate processes have
      start.arrive_and_wait();
      for (int k = 0; k < documents; ++k)
        ids[t][k] = store.find_or_create_campaign("c", json{{"name", "c"}, {"k", k}}, "0.1.0+a");
    });
  for (std::thread& th : pool) th.join();
  for (int k = 0; k < documents; ++k)
    for (int t = 1; t < threads; ++t) EXPECT_EQ(ids[t][k], ids[0][k]) << "document " << k;
  EXPECT_EQ(count("campaigns"), documents);
}

TEST_F(StoreTest, SameHashTwiceIsOneRow) {
  RunStore store(path_);
  const StoredRun first = store.put_run(sample_run(1));
  NewRun again = sample_run(1);
  again.input = json::parse(canonical_json(again.input));  // same meaning, rebuilt
  again.key = key_of(again.input, again.solver_version);
  again.outcome = "spall";  // a rerun must not overwrite
  const StoredRun second = store.put_run(again);
  EXPECT_EQ(second.id, first.id);
  EXPECT_EQ(second.outcome, "perforation");
  EXPECT_EQ(count("runs"), 1);
}

TEST_F(StoreTest, ConcurrentWritersOfOneHashEndWithOneRow) {
  constexpr int inputs = 40;
  { RunStore create(path_); }
  std::vector<std::int64_t> ids_a(inputs), ids_b(inputs);
  std::latch start(2);
  auto writer = [&](std::vector<std::int64_t>& ids) {
    RunStore store(path_);  // one connection per thread, as two processes would have
    start.arrive_and_wait();
    for (int i = 0; i < inputs; ++i) ids[i] = store.put_run(sample_run(i)).id;
  };
  std::thread a(writer, std::ref(ids_a));
  std::thread b(writer, std::ref(ids_b));
  a.join();
  b.join();
  EXPECT_EQ(ids_a, ids_b);
  EXPECT_EQ(std::set<std::int64_t>(ids_a.begin(), ids_a.end()).size(), std::size_t(inputs));
  EXPECT_EQ(count("runs"), inputs);
}

TEST_F(StoreTest, CampaignVelocityAndLinkRoundTrip) {
  RunStore store(path_);
  const json spec = {{"shield", "whipple"}, {"velocities_km_s", {3.0, 7.0}}, {"tolerance_mm", 0.05}};
  const std::int64_t id = store.create_campaign("whipple BLE", spec);
  const std::int64_t other = store.create_campaign("other", json::object());

  std::optional<Campaign> c = store.get_campaign(id);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->name, "whipple BLE");
  EXPECT_EQ(c->spec, spec);
  EXPECT_EQ(c->state, CampaignState::queued);
  EXPECT_FALSE(store.get_campaign(other + 1));

  store.set_campaign_state(id, CampaignState::error, "velocity 7 km/s: every run errored");
  c = store.get_campaign(id);
  EXPECT_EQ(c->state, CampaignState::error);
  EXPECT_EQ(c->error, "velocity 7 km/s: every run errored");
  store.set_campaign_state(id, CampaignState::running);
  EXPECT_EQ(store.get_campaign(id)->error, "");
  EXPECT_THROW(store.set_campaign_state(other + 1, CampaignState::done), StoreError);

  const std::vector<Campaign> all = store.list_campaigns();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, id);
  EXPECT_EQ(all[1].id, other);

  // Velocity rows: inserted, then replaced in place; listed by velocity.
  VelocityResult v7{id, 7.0, CampaignState::running, std::nullopt, 0.5, 2.0, 2, 1.1, json::array()};
  VelocityResult v3{id, 3.0, CampaignState::queued, std::nullopt, std::nullopt, std::nullopt, 0, 0.9, json::array()};
  store.upsert_velocity(v7);
  store.upsert_velocity(v3);
  v7.state = CampaignState::done;
  v7.d_c_mm = 1.0;
  v7.d_no_fail_mm = 0.98;
  v7.d_fail_mm = 1.02;
  v7.runs = 7;
  v7.anomalies = json::array({{{"kind", "non_monotonic"}, {"diameter_mm", 0.9}, {"outcome", "spall"}}});
  store.upsert_velocity(v7);
  const std::vector<VelocityResult> vs = store.velocities_of(id);
  ASSERT_EQ(vs.size(), 2u);
  EXPECT_DOUBLE_EQ(vs[0].velocity_km_s, 3.0);
  EXPECT_FALSE(vs[0].d_c_mm);
  EXPECT_DOUBLE_EQ(*vs[0].empirical_d_c_mm, 0.9);
  EXPECT_EQ(vs[1].state, CampaignState::done);
  EXPECT_DOUBLE_EQ(*vs[1].d_c_mm, 1.0);
  EXPECT_DOUBLE_EQ(*vs[1].d_no_fail_mm, 0.98);
  EXPECT_DOUBLE_EQ(*vs[1].d_fail_mm, 1.02);
  EXPECT_EQ(vs[1].runs, 7);
  EXPECT_EQ(vs[1].anomalies, v7.anomalies);
  EXPECT_TRUE(store.velocities_of(other).empty());

  // Bisection steps, linked out of order and twice: listed once each, by sequence.
  const StoredRun r0 = store.put_run(sample_run(0));
  const StoredRun r1 = store.put_run(sample_run(1));
  store.link_run(id, 7.0, 1, 1.5, r1.id);
  store.link_run(id, 7.0, 0, 1.0, r0.id);
  store.link_run(id, 7.0, 1, 1.5, r1.id);  // a resumed campaign replays its steps
  store.link_run(id, 3.0, 0, 1.0, r0.id);  // one run may serve several campaigns and velocities
  store.link_run(other, 7.0, 0, 1.0, r0.id);
  EXPECT_THROW(store.link_run(id, 7.0, 1, 1.25, r1.id), StoreError);  // same step, another diameter
  EXPECT_THROW(store.link_run(id, 7.0, 1, 1.5, r0.id), StoreError);  // same step, another run
  EXPECT_THROW(store.link_run(id, 7.0, 2, 1.5, r1.id + 99), StoreError);  // no such run
  EXPECT_THROW(store.link_run(other + 99, 7.0, 0, 1.5, r1.id), StoreError);  // no such campaign

  const std::vector<CampaignRun> steps = store.runs_of(id, 7.0);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].sequence, 0);
  EXPECT_DOUBLE_EQ(steps[0].diameter_mm, 1.0);
  EXPECT_EQ(steps[0].run.id, r0.id);
  EXPECT_EQ(steps[0].run.measurements, r0.measurements);
  EXPECT_EQ(steps[1].sequence, 1);
  EXPECT_EQ(steps[1].run.id, r1.id);
  EXPECT_EQ(store.runs_of(id, 3.0).size(), 1u);
  EXPECT_TRUE(store.runs_of(id, 5.0).empty());
  EXPECT_EQ(count("campaign_runs"), 4);

  // Transition-scan runs: linked out of order and twice, listed once each by diameter; one
  // diameter is one scene, so linking it to another run is refused.
  store.link_scan_run(id, 7.0, 1.5, r1.id);
  store.link_scan_run(id, 7.0, 1.0, r0.id);
  store.link_scan_run(id, 7.0, 1.5, r1.id);  // a resumed scan finds its run stored and links it again
  EXPECT_THROW(store.link_scan_run(id, 7.0, 1.5, r0.id), StoreError);
  EXPECT_THROW(store.link_scan_run(id, 7.0, 2.0, r1.id + 99), StoreError);  // no such run
  const std::vector<ScanRun> scanned = store.scan_runs_of(id, 7.0);
  ASSERT_EQ(scanned.size(), 2u);
  EXPECT_DOUBLE_EQ(scanned[0].diameter_mm, 1.0);
  EXPECT_EQ(scanned[0].run.id, r0.id);
  EXPECT_DOUBLE_EQ(scanned[1].diameter_mm, 1.5);
  EXPECT_EQ(scanned[1].run.measurements, r1.measurements);
  EXPECT_TRUE(store.scan_runs_of(id, 3.0).empty());
  EXPECT_EQ(count("campaign_runs"), 4);  // the scan is not a bisection step
}

TEST_F(StoreTest, QueueClaimIsExclusiveAcrossConnections) {
  constexpr int items = 60;
  {
    RunStore store(path_);
    for (int i = 0; i < items; ++i) store.enqueue(i % 2 ? WorkKind::run : WorkKind::campaign, 1000 + i);
  }
  std::vector<std::int64_t> claimed_a, claimed_b;
  std::latch start(2);
  auto worker = [&](const std::string& name, std::vector<std::int64_t>& claimed) {
    RunStore store(path_);
    start.arrive_and_wait();
    while (const std::optional<WorkItem> item = store.claim_next(name)) {
      EXPECT_EQ(item->state, WorkState::running);
      EXPECT_EQ(item->claimed_by, name);
      claimed.push_back(item->id);
      store.finish(item->id);
    }
  };
  std::thread a(worker, "worker-a", std::ref(claimed_a));
  std::thread b(worker, "worker-b", std::ref(claimed_b));
  a.join();
  b.join();
  std::set<std::int64_t> all(claimed_a.begin(), claimed_a.end());
  all.insert(claimed_b.begin(), claimed_b.end());
  EXPECT_EQ(claimed_a.size() + claimed_b.size(), std::size_t(items));  // nothing claimed twice
  EXPECT_EQ(all.size(), std::size_t(items));  // nothing missed

  RunStore store(path_);
  const std::optional<WorkItem> first = store.get_work(*all.begin());
  ASSERT_TRUE(first);
  EXPECT_EQ(first->state, WorkState::done);
  EXPECT_EQ(first->kind, WorkKind::campaign);
  EXPECT_EQ(first->ref_id, 1000);
  EXPECT_FALSE(store.claim_next("worker-c"));
}

TEST_F(StoreTest, StaleClaimsReturnToTheQueue) {
  RunStore store(path_);
  const std::int64_t a = store.enqueue(WorkKind::campaign, 1);
  const std::int64_t b = store.enqueue(WorkKind::run, 2);
  const std::int64_t cancelled = store.enqueue(WorkKind::run, 3);
  store.finish(cancelled, WorkState::cancelled);  // cancelled before any worker took it
  ASSERT_EQ(store.claim_next("dead-worker")->id, a);
  ASSERT_EQ(store.claim_next("live-worker")->id, b);
  store.finish(b);
  store.heartbeat(a);
  EXPECT_EQ(store.requeue_stale(1h), 0);  // a fresh claim is left alone
  EXPECT_EQ(store.requeue_stale(0s), 1);  // "every running item": a restarted server alone on the file
  const std::optional<WorkItem> back = store.get_work(a);
  EXPECT_EQ(back->state, WorkState::queued);
  EXPECT_EQ(back->claimed_by, "");
  const std::optional<WorkItem> reclaimed = store.claim_next("new-worker");
  ASSERT_TRUE(reclaimed);
  EXPECT_EQ(reclaimed->id, a);
  EXPECT_EQ(reclaimed->claimed_by, "new-worker");
  EXPECT_FALSE(store.claim_next("new-worker"));
  EXPECT_EQ(store.get_work(cancelled)->state, WorkState::cancelled);
  EXPECT_THROW(store.finish(a, WorkState::queued), StoreError);
  EXPECT_THROW(store.finish(cancelled + 1), StoreError);
}

// Writes one byte to fd, for a parent waiting on the child's progress.
void signal_parent(int fd, char byte = 'x') {
  if (::write(fd, &byte, 1) != 1) ::_exit(3);
}

TEST_F(StoreTest, ProcessKilledInsideWriteTransactionLeavesNoPartialRows) {
  { RunStore create(path_); }
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Child: a write transaction with rows in two tables, left open until the parent kills it.
    ::close(pipe_fds[0]);
    try {
      Database db(path_, 5s);
      db.exec_script("BEGIN IMMEDIATE");
      Statement campaign(db,
                         "INSERT INTO campaigns (name, spec_json, state, created_at, updated_at) "
                         "VALUES ('half-written', '{}', 'running', 'now', 'now')");
      campaign.run();
      Statement run(db,
                    "INSERT INTO runs (input_hash, input_json, solver_version, status, result_json, wall_s, "
                    "created_at) VALUES (?1, '{}', '0.1.0', 'ok', '{}', 1.0, 'now')");
      run.bind(1, std::string(64, 'a')).run();
      signal_parent(pipe_fds[1]);
      for (;;) ::pause();
    } catch (...) {
      ::_exit(2);
    }
  }
  ::close(pipe_fds[1]);
  char byte = 0;
  ASSERT_EQ(::read(pipe_fds[0], &byte, 1), 1) << "the child failed before its transaction was open";
  ::close(pipe_fds[0]);
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));

  RunStore store(path_);  // the killed writer's lock is gone: this must neither block nor fail
  EXPECT_TRUE(store.list_campaigns().empty());
  EXPECT_FALSE(store.find_run(std::string(64, 'a')));
  EXPECT_EQ(count("runs"), 0);
  Database db(path_, 5s);
  Statement check(db, "PRAGMA integrity_check");
  ASSERT_TRUE(check.step());
  EXPECT_EQ(check.column_text(0), "ok");
  EXPECT_GT(store.put_run(sample_run(0)).id, 0);  // and writable again
}

TEST_F(StoreTest, ProcessKilledBetweenPutsLosesNoCommittedRun) {
  { RunStore create(path_); }
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Child: stores runs as fast as it can, reporting each input index once put_run has returned.
    ::close(pipe_fds[0]);
    try {
      RunStore store(path_);
      for (int i = 0; i < 100000; ++i) {
        store.put_run(sample_run(i));
        signal_parent(pipe_fds[1], static_cast<char>(i % 128));
      }
    } catch (...) {
      ::_exit(2);
    }
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  char byte = 0;
  ASSERT_EQ(::read(pipe_fds[0], &byte, 1), 1);
  std::this_thread::sleep_for(200ms);  // kill it somewhere in the middle of a later put
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  int reported = 1;
  while (::read(pipe_fds[0], &byte, 1) == 1) ++reported;
  ::close(pipe_fds[0]);

  RunStore store(path_);
  const std::int64_t stored = count("runs");
  EXPECT_GE(stored, reported);  // every put that returned is there
  EXPECT_LE(stored, reported + 1);  // at most the one the kill interrupted after its commit
  RecordProperty("runs_stored_before_kill", static_cast<int>(stored));
  for (int i = 0; i < stored; ++i) {  // complete rows, in order, none skipped
    const std::optional<StoredRun> run = store.find_run(key_of(scene_input(i), "0.1.0"));
    ASSERT_TRUE(run) << "input " << i;
    EXPECT_EQ(run->result, sample_run(i).result);
    EXPECT_EQ(run->outcome, "perforation");
  }
  EXPECT_EQ(store.put_run(sample_run(0)).id, store.find_run(key_of(scene_input(0), "0.1.0"))->id);  // reused
  EXPECT_EQ(count("runs"), stored);
}

TEST_F(StoreTest, InjectionAttemptIsStoredLiterally) {
  RunStore store(path_);
  const std::string name = "x'); DROP TABLE runs; --\" OR 1=1; \xE2\x80\x94 ";
  const std::int64_t id = store.create_campaign(name, {{"note", "'; DELETE FROM campaigns; --"}});
  const std::optional<Campaign> c = store.get_campaign(id);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->name, name);
  EXPECT_EQ(c->spec["note"], "'; DELETE FROM campaigns; --");
  NewRun injected = new_run({{"name", name}}, "0'; --");
  injected.result = {{"status", "ok"}};
  const StoredRun run = store.put_run(injected);
  EXPECT_EQ(store.find_run(run.input_hash)->solver_version, "0'; --");
  EXPECT_EQ(count("runs"), 1);
  EXPECT_EQ(count("campaigns"), 1);
}

// A store over many pages of every kind: table leaves and interiors of runs, their key index,
// overflow pages of a large result, the campaign tables. Closed, so the WAL is checkpointed into
// the file and every page is the file's own.
void fill_store(const std::string& path) {
  RunStore store(path);
  for (int i = 0; i < 120; ++i) store.put_run(sample_run(i));
  NewRun large = sample_run(1000);
  large.result["log"] = std::string(30000, 'x');
  store.put_run(large);
  const std::int64_t c = store.create_campaign("c", {{"name", "c"}});
  for (int i = 0; i < 10; ++i)
    store.link_run(c, 7.0, i, 1.0 + 0.01 * i, store.find_run(key_of(scene_input(i), "0.1.0"))->id);
}

// Issue 14: 6 of 14 single-page overwrites of a store went unnoticed. Every open now runs PRAGMA
// quick_check; each of 14 pages spread over the file, overwritten with random bytes, is refused
// as damaged when the store is opened, before anything is read.
TEST_F(StoreTest, EachOfFourteenOverwrittenPagesIsRefusedAsDamagedOnOpen) {
  fill_store(path_);
  constexpr std::size_t page = 4096;  // SQLite's default page size
  const std::size_t pages = fs::file_size(path_) / page;
  ASSERT_GE(pages, 28u);
  std::mt19937 random(14);
  int refused = 0;
  for (int i = 0; i < 14; ++i) {
    const std::size_t target = 1 + i * (pages - 1) / 13;  // 1-based, the first and the last included
    const fs::path copy = dir_ / ("damaged_" + std::to_string(target) + ".db");
    fs::copy_file(path_, copy);
    {
      std::fstream file(copy, std::ios::in | std::ios::out | std::ios::binary);
      file.seekp(static_cast<std::streamoff>((target - 1) * page));
      for (std::size_t b = 0; b < page; ++b) file.put(static_cast<char>(random() & 0xff));
    }
    try {
      RunStore store(copy.string());
      ADD_FAILURE() << "page " << target << " of " << pages << " overwritten: opened";
    } catch (const StoreDamaged& e) {
      ++refused;
      const std::string message = e.what();
      EXPECT_NE(message.find("damaged"), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  std::printf("overwritten pages refused as damaged: %d of 14 (a store of %zu pages)\n", refused, pages);
  EXPECT_EQ(refused, 14);
}

// Runs `hvi` as a user who cannot write the store or its folder (nobody, when the tests run as
// root: root writes any file); returns its exit status and stdout.
std::pair<int, std::string> run_hvi_as_reader(const std::vector<std::string>& args, const fs::path& out) {
  const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fd, 1);
    if (::geteuid() == 0 && (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0)) _exit(99);
    std::vector<std::string> argv_s = {HVI_BINARY};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(HVI_BINARY, argv.data());
    _exit(98);
  }
  ::close(fd);
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

TEST_F(StoreTest, HviBleReadsAStoreItCannotWriteAndRefusesADamagedOne) {
  {
    RunStore store(path_);
    store.create_campaign("tiny", load_campaign(std::string(HVI_SOURCE_DIR) + "/configs/campaigns/monolithic.json",
                                                {"velocities_km_s=[3]"})
                                      .to_json());
  }
  ASSERT_FALSE(fs::exists(path_ + "-wal"));
  const std::string before = [&] {
    std::ifstream in(path_, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
  }();
  fs::permissions(path_, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                            fs::perms::others_exec);
  const fs::path out = fs::temp_directory_path() / ("hvi_store_ble_" + std::to_string(::getpid()) + ".txt");
  const auto [status, text] = run_hvi_as_reader({"ble", "--db", path_}, out);
  EXPECT_EQ(status, 0) << text;
  EXPECT_NE(text.find("campaign 1 (tiny"), std::string::npos) << text;
  std::ifstream in(path_, std::ios::binary);
  std::stringstream after;
  after << in.rdbuf();
  EXPECT_EQ(after.str(), before);  // not a byte written
  EXPECT_FALSE(fs::exists(path_ + "-wal"));

  // The same store with its last page overwritten: exit 2, nothing shown.
  fs::permissions(path_, fs::perms::owner_write, fs::perm_options::add);
  {
    std::fstream file(path_, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(-4096, std::ios::end);
    file << std::string(4096, '\x5a');
  }
  const auto [damaged_status, damaged_text] = run_hvi_as_reader({"ble", "--db", path_}, out);
  EXPECT_EQ(damaged_status, 2) << damaged_text;
  EXPECT_EQ(damaged_text, "");
  fs::remove(out);
}

}  // namespace
}  // namespace hvi
