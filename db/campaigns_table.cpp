#include "run_store.hpp"

#include "store_rows.hpp"

// The campaigns, campaign_velocities, campaign_runs, campaign_mesh_checks and campaign_scan_runs
// tables: campaign documents, each velocity's bracket, each bisection step, each bracket end rerun
// at a finer mesh, each run of the transition scan.
namespace hvi {

using nlohmann::json;
using namespace store_rows;

namespace {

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

}  // namespace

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
    if (input_hash(parse_column(select, 1, "campaigns.spec_json")) != hash) continue;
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
    throw StoreError(db_.path() + ": campaign " + std::to_string(campaign_id) + " step " + std::to_string(sequence) +
                     " at " + std::to_string(velocity_km_s) + " km/s is already linked to another run or diameter");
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

void RunStore::link_mesh_check_run(const MeshCheckLink& link) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement upsert(db_,
                   "INSERT INTO campaign_mesh_checks (campaign_id, velocity_km_s, bracket_end, diameter_mm, "
                   "shield_mesh_mm, run_id) VALUES (?1, ?2, ?3, ?4, ?5, ?6) "
                   "ON CONFLICT (campaign_id, velocity_km_s, bracket_end) DO UPDATE SET "
                   "diameter_mm = excluded.diameter_mm, shield_mesh_mm = excluded.shield_mesh_mm, "
                   "run_id = excluded.run_id");
  upsert.bind(1, link.campaign_id).bind(2, link.velocity_km_s).bind(3, to_string(link.end));
  upsert.bind(4, link.diameter_mm).bind(5, link.shield_mesh_mm).bind(6, link.run_id);
  upsert.run();
  tx.commit();
}

std::vector<MeshCheckRun> RunStore::mesh_checks_of(std::int64_t campaign_id, double velocity_km_s) {
  std::lock_guard lock(mutex_);
  // As in runs_of: the two tables share no column name.
  Statement select(db_, sql({"SELECT bracket_end, diameter_mm, shield_mesh_mm, ", run_columns,
                             " FROM campaign_mesh_checks JOIN runs ON runs.id = campaign_mesh_checks.run_id "
                             "WHERE campaign_id = ?1 AND velocity_km_s = ?2 ORDER BY bracket_end DESC"}));
  select.bind(1, campaign_id).bind(2, velocity_km_s);
  std::vector<MeshCheckRun> out;
  while (select.step()) {
    MeshCheckRun check;
    check.end = parse_bracket_end(select.column_text(0));
    check.diameter_mm = select.column_double(1);
    check.shield_mesh_mm = select.column_double(2);
    check.run = read_run(select, 3);
    out.push_back(std::move(check));
  }
  return out;
}

void RunStore::link_scan_run(std::int64_t campaign_id, double velocity_km_s, double diameter_mm, std::int64_t run_id) {
  std::lock_guard lock(mutex_);
  Transaction tx(db_);
  Statement insert(db_,
                   "INSERT INTO campaign_scan_runs (campaign_id, velocity_km_s, diameter_mm, run_id) "
                   "VALUES (?1, ?2, ?3, ?4) ON CONFLICT (campaign_id, velocity_km_s, diameter_mm) DO NOTHING");
  insert.bind(1, campaign_id).bind(2, velocity_km_s).bind(3, diameter_mm).bind(4, run_id);
  insert.run();
  Statement stored(db_,
                   "SELECT run_id FROM campaign_scan_runs "
                   "WHERE campaign_id = ?1 AND velocity_km_s = ?2 AND diameter_mm = ?3");
  stored.bind(1, campaign_id).bind(2, velocity_km_s).bind(3, diameter_mm);
  if (!stored.step() || stored.column_int(0) != run_id)
    throw StoreError(db_.path() + ": campaign " + std::to_string(campaign_id) + " scan diameter " +
                     std::to_string(diameter_mm) + " mm at " + std::to_string(velocity_km_s) +
                     " km/s is already linked to another run");
  tx.commit();
}

std::vector<ScanRun> RunStore::scan_runs_of(std::int64_t campaign_id, double velocity_km_s) {
  std::lock_guard lock(mutex_);
  // As in runs_of: the two tables share no column name.
  Statement select(db_, sql({"SELECT diameter_mm, ", run_columns,
                             " FROM campaign_scan_runs JOIN runs ON runs.id = campaign_scan_runs.run_id "
                             "WHERE campaign_id = ?1 AND velocity_km_s = ?2 ORDER BY diameter_mm"}));
  select.bind(1, campaign_id).bind(2, velocity_km_s);
  std::vector<ScanRun> out;
  while (select.step()) {
    ScanRun scan;
    scan.diameter_mm = select.column_double(0);
    scan.run = read_run(select, 1);
    out.push_back(std::move(scan));
  }
  return out;
}

}  // namespace hvi
