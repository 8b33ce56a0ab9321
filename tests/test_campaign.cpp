// Campaigns (SPEC §6, issue 4): the document's validation, the rules that turn a shield and a
// (velocity, diameter) into a run, the empirical curve beside it, and real campaigns end to end
// through the `hvi` binary: a small two-velocity campaign, its reuse, and its resume after kill -9.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "ballistic_limit_equations.hpp"
#include "campaign_runner.hpp"
#include "campaign_spec.hpp"
#include "failure_transition.hpp"
#include "input_hash.hpp"
#include "json_reader.hpp"
#include "real_shots.hpp"
#include "real_shots_report.hpp"
#include "real_shots_scan.hpp"
#include "run_key.hpp"
#include "scene_io.hpp"
#include "solver_build.hpp"
#include "transition_scan.hpp"

using namespace hvi;
using nlohmann::json;
namespace fs = std::filesystem;

extern char** environ;

namespace {

const std::string source_dir = HVI_SOURCE_DIR;
const std::string monolithic_campaign = source_dir + "/configs/campaigns/monolithic.json";
const std::string whipple_campaign = source_dir + "/configs/campaigns/whipple.json";

// The small real campaign of the tests: the monolithic shield at two velocities with a coarse
// tolerance, the projectile four elements across (each run takes about a second).
const std::vector<std::string> small_campaign = {"velocities_km_s=[3,7]", "tolerance_mm=0.4",
                                                 "diameter_bracket_mm=[0.5,4]", "projectile_elements_per_diameter=4"};

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hvi_test_campaign_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string config_error_field(const std::vector<std::string>& overrides) {
  try {
    load_campaign(monolithic_campaign, overrides);
  } catch (const ConfigError& e) {
    return e.field;
  }
  return "(accepted)";
}

pid_t spawn_hvi(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv_s = {HVI_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, (log.string() + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, HVI_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run_hvi(const std::vector<std::string>& args, const fs::path& log) { return wait_exit(spawn_hvi(args, log)); }

std::vector<std::string> campaign_args(const fs::path& db) {
  std::vector<std::string> args = {"campaign", monolithic_campaign,
                                   "--db",     db.string(),
                                   "--jobs",   "2",
                                   "--out",    (db.parent_path() / "out").string()};
  for (const std::string& s : small_campaign) {
    args.push_back("--set");
    args.push_back(s);
  }
  return args;
}

json ble_json(const fs::path& db, const fs::path& log) {
  EXPECT_EQ(run_hvi({"ble", "--db", db.string(), "--json"}, log), 0);
  return json::parse(std::ifstream(log));
}

// Every link of every velocity, in order, and the number of distinct stored runs.
struct StoreCensus {
  std::map<double, std::vector<CampaignRun>> steps;
  int runs = 0;
};
StoreCensus census(const fs::path& db, std::int64_t campaign) {
  RunStore store(db.string());
  StoreCensus c;
  std::set<std::int64_t> ids;
  for (const VelocityResult& v : store.velocities_of(campaign)) {
    c.steps[v.velocity_km_s] = store.runs_of(campaign, v.velocity_km_s);
    for (const CampaignRun& r : c.steps[v.velocity_km_s]) ids.insert(r.run.id);
  }
  c.runs = static_cast<int>(ids.size());
  return c;
}

}  // namespace

TEST(CampaignSpec, DefaultsAreTheIssuesAndTheShieldIsInlined) {
  const CampaignSpec spec = load_campaign(whipple_campaign);
  EXPECT_EQ(spec.name, "whipple");
  ASSERT_EQ(spec.velocities_km_s.size(), 14u);
  EXPECT_EQ(spec.velocities_km_s.front(), 1.0);
  EXPECT_EQ(spec.velocities_km_s.back(), 14.0);
  EXPECT_EQ(spec.d_lo_mm, 0.5);
  EXPECT_EQ(spec.d_hi_mm, 10.0);
  EXPECT_EQ(spec.tolerance_mm, 0.1);
  EXPECT_EQ(spec.shield["rear_wall"]["thickness_mm"], 3.2);
  EXPECT_EQ(spec.shield["rear_wall"]["standoff_mm"], 100);
  EXPECT_EQ(spec.shield["bumper"]["thickness_mm"], 1.2);
}

TEST(CampaignSpec, BadInputNamesTheField) {
  EXPECT_EQ(config_error_field({"tolerence_mm=0.1"}), "tolerence_mm");
  EXPECT_EQ(config_error_field({"velocities_km_s=[3,-1]"}), "velocities_km_s[1]");
  EXPECT_EQ(config_error_field({"velocities_km_s=[]"}), "velocities_km_s");
  EXPECT_EQ(config_error_field({"velocities_km_s=[3,3]"}), "velocities_km_s");
  EXPECT_EQ(config_error_field({"diameter_bracket_mm=[4,2]"}), "diameter_bracket_mm");
  EXPECT_EQ(config_error_field({"diameter_bracket_mm=[1,2,3]"}), "diameter_bracket_mm");
  EXPECT_EQ(config_error_field({"tolerance_mm=50"}), "tolerance_mm");
  EXPECT_EQ(config_error_field({"shield=no_such_scene.json"}), "shield");
  EXPECT_EQ(config_error_field({"shield.target.thickness_mm=-4"}), "shield.target.thickness_mm");
  EXPECT_EQ(config_error_field({"shield.classify.enabled=false"}), "shield.classify.enabled");
  EXPECT_EQ(config_error_field({"shield_mesh_mm=0"}), "shield_mesh_mm");
  EXPECT_EQ(config_error_field({"projectile_elements_per_diameter=-1"}), "projectile_elements_per_diameter");
  EXPECT_EQ(config_error_field({"mesh_check=1"}), "mesh_check");
  EXPECT_EQ(config_error_field({}), "(accepted)");
}

// The old rule's key refined the whole scene; it is refused by name, with its replacement.
TEST(CampaignSpec, TheOldMeshRuleKeyIsRefusedNamingItsReplacement) {
  try {
    load_campaign(monolithic_campaign, {"min_elements_per_diameter=8"});
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "min_elements_per_diameter");
    EXPECT_NE(std::string(e.what()).find("projectile_elements_per_diameter"), std::string::npos) << e.what();
  }
}

// Shield mesh precedence: the campaign's shield_mesh_mm, else the shield scene's mesh.size_mm, else
// the default (0.25 mm); the resolved value is stored in the document.
TEST(CampaignSpec, ShieldMeshComesFromTheCampaignThenTheShieldThenTheDefault) {
  EXPECT_EQ(load_campaign(monolithic_campaign).mesh_rule.shield_mesh_mm, 0.25);  // the scene's own 0.25
  EXPECT_EQ(load_campaign(monolithic_campaign, {"shield.mesh.size_mm=0.5"}).mesh_rule.shield_mesh_mm, 0.5);
  const CampaignSpec both = load_campaign(monolithic_campaign, {"shield.mesh.size_mm=0.5", "shield_mesh_mm=1"});
  EXPECT_EQ(both.mesh_rule.shield_mesh_mm, 1.0);
  EXPECT_EQ(both.to_json()["shield_mesh_mm"], 1.0);
  json doc = load_json_file(monolithic_campaign);
  doc["shield"] = load_json_file(source_dir + "/configs/scenes/monolithic.json");
  doc["shield"].erase("mesh");
  EXPECT_EQ(campaign_from_json(doc, "").mesh_rule.shield_mesh_mm, default_shield_mesh_mm);
  EXPECT_EQ(campaign_from_json(doc, "").mesh_rule.projectile_elements_per_diameter, 8.0);
  EXPECT_FALSE(campaign_from_json(doc, "").mesh_check);
}

TEST(CampaignSpec, RunSceneAppliesTheMeshAndEndTimeRules) {
  const CampaignSpec whipple = load_campaign(whipple_campaign);
  // The shield keeps one mesh for every diameter; the projectile gets the shield's size when large,
  // 8 elements across its diameter when small.
  for (const double d : {4.0, 1.0, 0.5}) {
    EXPECT_DOUBLE_EQ(campaign_run_scene(whipple, 7, d)["mesh"]["size_mm"].get<double>(), 0.25) << d;
    EXPECT_NEAR(campaign_run_scene(whipple, 7, d)["mesh"]["projectile_size_mm"].get<double>(), std::min(0.25, d / 8),
                1e-12)
        << d;
  }
  // The scene the solver reads: plates at size, the sphere at projectile_size.
  const Scene small = scene_from_json(campaign_run_scene(whipple, 7, 1.0), "small");
  EXPECT_DOUBLE_EQ(small.mesh.size, 0.25e-3);
  EXPECT_NEAR(small.mesh.projectile_size, 0.125e-3, 1e-15);
  // Projectile rule off: the projectile at the shield mesh. The mesh check's finer mesh halves the
  // shield and keeps the rule.
  const CampaignSpec off = load_campaign(whipple_campaign, {"projectile_elements_per_diameter=0"});
  EXPECT_DOUBLE_EQ(campaign_run_scene(off, 7, 1.0)["mesh"]["projectile_size_mm"].get<double>(), 0.25);
  const json finer = campaign_run_scene(whipple, 7, 1.6, finer_mesh(whipple.mesh_rule));
  EXPECT_DOUBLE_EQ(finer["mesh"]["size_mm"].get<double>(), 0.125);
  EXPECT_DOUBLE_EQ(finer["mesh"]["projectile_size_mm"].get<double>(), 0.125);  // min(0.125, 1.6 / 8 = 0.2)
  // The run key follows the mesh: another shield or projectile mesh is another run.
  EXPECT_NE(define_run(finer).key, define_run(campaign_run_scene(whipple, 7, 1.6)).key);
  EXPECT_NE(define_run(campaign_run_scene(off, 7, 1.0)).key, define_run(campaign_run_scene(whipple, 7, 1.0)).key);
  // End time: standoff / (0.5 V) to cross, plus the shield's end_us after it.
  const double after = whipple.shield["time"]["end_us"].get<double>();
  EXPECT_NEAR(campaign_run_scene(whipple, 2, 4.0)["time"]["end_us"].get<double>(), 100.0 / 1.0 + after, 1e-3);
  EXPECT_NEAR(campaign_run_scene(whipple, 10, 4.0)["time"]["end_us"].get<double>(), 100.0 / 5.0 + after, 1e-3);
  // The request is deterministic: diameters on the 1e-4 mm grid hash the same.
  EXPECT_EQ(input_hash(campaign_run_scene(whipple, 7, 4.00001)), input_hash(campaign_run_scene(whipple, 7, 4.0)));
  EXPECT_NE(input_hash(campaign_run_scene(whipple, 7, 4.001)), input_hash(campaign_run_scene(whipple, 7, 4.0)));
  const json scene = campaign_run_scene(whipple, 7, 4.0);
  EXPECT_EQ(scene["projectile"]["diameter_mm"], 4.0);
  EXPECT_EQ(scene["projectile"]["velocity_km_s"], 7.0);
}

// The Christiansen values of reference/ble.md's table of this project's shields (cm there).
TEST(CampaignSpec, EmpiricalCurveIsTheHandbooksForEachShield) {
  const CampaignSpec whipple = load_campaign(whipple_campaign);
  const CampaignSpec mono = load_campaign(monolithic_campaign);
  const std::map<double, double> whipple_cm = {{1, 0.4657}, {3, 0.2327}, {7, 0.5759}, {14, 0.3628}};
  const std::map<double, double> mono_cm = {{1, 0.3706}, {3, 0.1852}, {7, 0.1084}, {14, 0.0700}};
  for (const auto& [v, d] : whipple_cm)
    EXPECT_NEAR(empirical_critical_diameter_mm(whipple.shield, v), 10 * d, 10 * d * 1e-3) << v;
  for (const auto& [v, d] : mono_cm)
    EXPECT_NEAR(empirical_critical_diameter_mm(mono.shield, v), 10 * d, 10 * d * 1e-3) << v;
  std::string note;
  empirical_critical_diameter_mm(mono.shield, 14, &note);
  EXPECT_NE(note.find("extrapol"), std::string::npos) << note;
}

// An oblique shield (projectile.obliquity_deg) is compared with the equations' obliquity form
// (ble.md): the same value as the equation at that angle, and not the normal-incidence one.
TEST(CampaignSpec, EmpiricalCurveOfAnObliqueShieldUsesTheAngle) {
  CampaignSpec whipple = load_campaign(whipple_campaign);
  const double normal = empirical_critical_diameter_mm(whipple.shield, 7);
  whipple.shield["projectile"]["obliquity_deg"] = 45;
  ble::Impact impact = ble::aluminium_sphere(7);
  impact.angle_deg = 45;
  const ble::CriticalDiameter dc = ble::whipple_critical_diameter(ble::project_whipple(), impact);
  ASSERT_TRUE(dc.valid);
  EXPECT_NEAR(empirical_critical_diameter_mm(whipple.shield, 7), dc.diameter_mm(), 1e-9);
  EXPECT_GT(std::abs(dc.diameter_mm() - normal), 0.05 * normal);
}

// A small real campaign end to end, then the same command again: every run is reused.
TEST(CampaignEndToEnd, SmallCampaignBracketsEachVelocityAndIsReusedWhole) {
  const fs::path dir = scratch("e2e");
  const fs::path db = dir / "hvi.db";
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_hvi(campaign_args(db), dir / "campaign.log"), 0);
  const double first_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const json doc = ble_json(db, dir / "ble.json");
  ASSERT_EQ(doc["state"], "done");
  ASSERT_EQ(doc["velocities"].size(), 2u);
  for (const json& v : doc["velocities"]) {
    SCOPED_TRACE(v.dump());
    EXPECT_EQ(v["state"], "done");
    ASSERT_TRUE(v["d_c_mm"].is_number());
    const double lo = v["d_no_fail_mm"], hi = v["d_fail_mm"];
    EXPECT_LT(lo, hi);
    EXPECT_LT(hi - lo, 0.4);
    EXPECT_NEAR(v["d_c_mm"].get<double>(), 0.5 * (lo + hi), 1e-9);
    EXPECT_TRUE(v["empirical_d_c_mm"].is_number());
    // The bracket is what the runs say: every hold at or below it, every failure at or above.
    int counted = 0;
    for (const json& e : v["evaluations"]) {
      if (e["status"] != "ok") continue;
      ++counted;
      if (e["outcome"] == "no_failure") EXPECT_LE(e["diameter_mm"].get<double>(), lo + 1e-9);
      else EXPECT_GE(e["diameter_mm"].get<double>(), hi - 1e-9);
    }
    EXPECT_GE(counted, 2);
    EXPECT_EQ(v["runs"].get<int>(), static_cast<int>(v["evaluations"].size()));
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "ble.svg"));

  // Again: the same campaign (same id), nothing simulated.
  const StoreCensus before = census(db, doc["campaign_id"].get<int>());
  ASSERT_EQ(run_hvi(campaign_args(db), dir / "campaign2.log"), 0);
  const json again = ble_json(db, dir / "ble2.json");
  EXPECT_EQ(again["campaign_id"], doc["campaign_id"]);
  EXPECT_EQ(again["velocities"], doc["velocities"]);
  std::ifstream err(dir / "campaign2.log.err");
  const std::string progress((std::istreambuf_iterator<char>(err)), {});
  EXPECT_EQ(progress.find("->"), std::string::npos) << "a stored step was run again:\n" << progress;
  EXPECT_EQ(census(db, doc["campaign_id"].get<int>()).runs, before.runs);
  RecordProperty("first_campaign_s", std::to_string(first_s));
}

// hvi campaign --mesh-check: after the search, both bracket ends are rerun at half the shield mesh
// (1 mm -> 0.5 mm here: one velocity, a loose tolerance, seconds in all), stored like every run and
// shown in the BLE with mesh_sensitive = (an end's verdict changed); the same command again
// simulates nothing.
TEST(CampaignEndToEnd, MeshCheckRerunsTheBracketEndsAtHalfTheShieldMesh) {
  const fs::path dir = scratch("mesh_check");
  const fs::path db = dir / "hvi.db";
  std::vector<std::string> args = {"campaign", monolithic_campaign,    "--db",        db.string(), "--jobs", "1",
                                   "--out",    (dir / "out").string(), "--mesh-check"};
  for (const char* s : {"velocities_km_s=[3]", "tolerance_mm=1", "diameter_bracket_mm=[0.5,4]", "shield_mesh_mm=1",
                        "projectile_elements_per_diameter=4"}) {
    args.push_back("--set");
    args.push_back(s);
  }
  ASSERT_EQ(run_hvi(args, dir / "campaign.log"), 0);
  const json doc = ble_json(db, dir / "ble.json");
  // The curve says its mesh.
  EXPECT_EQ(doc["shield_mesh_mm"], 1.0);
  EXPECT_EQ(doc["projectile_elements_per_diameter"], 4.0);
  EXPECT_EQ(doc["mesh_check"], true);
  ASSERT_EQ(doc["velocities"].size(), 1u);
  const json& v = doc["velocities"][0];
  ASSERT_TRUE(v["d_no_fail_mm"].is_number() && v["d_fail_mm"].is_number()) << v.dump(2);
  const json& check = v["mesh_check"];
  ASSERT_TRUE(check.is_object()) << v.dump(2);
  EXPECT_EQ(check["shield_mesh_mm"], 0.5);

  RunStore store(db.string());
  const std::int64_t id = doc["campaign_id"].get<std::int64_t>();
  // Every bisection step ran on the one shield mesh, the projectile by the rule.
  for (const CampaignRun& step : store.runs_of(id, 3)) {
    EXPECT_EQ(step.run.input["mesh"]["size_mm"], 1.0) << step.diameter_mm;
    EXPECT_NEAR(step.run.input["mesh"]["projectile_size_mm"].get<double>(), std::min(1.0, step.diameter_mm / 4), 1e-4);
  }
  const std::vector<MeshCheckRun> checks = store.mesh_checks_of(id, 3);
  ASSERT_EQ(checks.size(), 2u);
  EXPECT_EQ(checks[0].end, BracketEnd::no_fail);
  EXPECT_EQ(checks[1].end, BracketEnd::fail);
  bool any_changed = false;
  for (const MeshCheckRun& c : checks) {
    const bool no_fail_end = c.end == BracketEnd::no_fail;
    const std::string name = no_fail_end ? "d_no_fail" : "d_fail";
    SCOPED_TRACE(name);
    // The bracket end itself, rerun at the finer mesh (the projectile by the same rule) and stored.
    EXPECT_EQ(c.diameter_mm, v[name + "_mm"].get<double>());
    EXPECT_EQ(c.shield_mesh_mm, 0.5);
    EXPECT_EQ(c.run.input["mesh"]["size_mm"], 0.5);
    EXPECT_NEAR(c.run.input["mesh"]["projectile_size_mm"].get<double>(), std::min(0.5, c.diameter_mm / 4), 1e-4);
    ASSERT_TRUE(store.find_run(c.run.input_hash));
    EXPECT_EQ(store.find_run(c.run.input_hash)->id, c.run.id);
    ASSERT_EQ(c.run.status, "ok") << c.run.error;
    // The BLE carries its outcome, and whether the verdict changed from the end's own.
    const json& end = check[name];
    ASSERT_TRUE(end.is_object()) << check.dump(2);
    EXPECT_EQ(end["run_id"], c.run.id);
    EXPECT_EQ(end["diameter_mm"], c.diameter_mm);
    EXPECT_EQ(end["outcome"], c.run.outcome);
    const bool fails = c.run.outcome == "perforation" || c.run.outcome == "spall";
    const bool changed = no_fail_end ? fails : !fails;
    EXPECT_EQ(end["verdict_changed"], changed);
    any_changed = any_changed || changed;
  }
  EXPECT_EQ(check["mesh_sensitive"], any_changed);
  std::ifstream table(dir / "campaign.log");
  const std::string text((std::istreambuf_iterator<char>(table)), {});
  EXPECT_NE(text.find("mesh: shield 1 mm, projectile min(1 mm, d / 4)"), std::string::npos) << text;
  EXPECT_NE(text.find("mesh check: bracket ends rerun at shield 0.5 mm"), std::string::npos) << text;

  // Again: the same campaign, every run (the mesh check's too) found stored.
  ASSERT_EQ(run_hvi(args, dir / "campaign2.log"), 0);
  EXPECT_EQ(ble_json(db, dir / "ble2.json")["velocities"], doc["velocities"]);
  std::ifstream err(dir / "campaign2.log.err");
  const std::string progress((std::istreambuf_iterator<char>(err)), {});
  EXPECT_EQ(progress.find("->"), std::string::npos) << "a stored run was run again:\n" << progress;
  fs::remove_all(dir);
}

// hvi campaign --transition-scan: after the search, the grid around d_c is run (any stored run is
// reused: here the same campaign's bisection, run first without the scan, costs nothing again), each
// grid run is linked to the campaign, and the BLE fits d50 to every verdict at the velocity; the
// same command again simulates nothing.
TEST(CampaignEndToEnd, TransitionScanRunsTheGridAroundDcAndFitsEveryVerdict) {
  const fs::path dir = scratch("transition_scan");
  const fs::path db = dir / "hvi.db";
  std::vector<std::string> args = {"campaign", monolithic_campaign,   "--db", db.string(), "--jobs", "2",
                                   "--out",    (dir / "out").string()};
  for (const char* s : {"velocities_km_s=[3]", "tolerance_mm=0.4", "diameter_bracket_mm=[0.5,4]", "shield_mesh_mm=1",
                        "projectile_elements_per_diameter=4"}) {
    args.push_back("--set");
    args.push_back(s);
  }
  // A campaign without a scan keeps the document (and so the hash) it had before scans existed.
  EXPECT_FALSE(load_campaign(monolithic_campaign).to_json().contains("transition_scan"));
  ASSERT_EQ(run_hvi(args, dir / "plain.log"), 0);
  const json plain = ble_json(db, dir / "plain.json");
  EXPECT_TRUE(plain["transition_scan"].is_null());
  EXPECT_TRUE(plain["velocities"][0]["transition"].is_null());

  args.insert(args.end(), {"--transition-scan", "--set", "transition_scan.points=7"});
  ASSERT_EQ(run_hvi(args, dir / "scan.log"), 0);
  const json doc = ble_json(db, dir / "scan.json");
  EXPECT_NE(doc["campaign_id"], plain["campaign_id"]);  // another document, another campaign
  EXPECT_EQ(doc["transition_scan"], json({{"points", 7}, {"half_width_pct", 20.0}}));
  const json& v = doc["velocities"][0];
  ASSERT_TRUE(v["d_c_mm"].is_number()) << v.dump(2);
  EXPECT_EQ(v["d_c_mm"], plain["velocities"][0]["d_c_mm"]);  // the same search, replayed from the store
  const json& t = v["transition"];
  ASSERT_TRUE(t.is_object()) << v.dump(2);
  const std::vector<double> grid = transition_scan_diameters({7, 20}, v["d_c_mm"].get<double>(), 0.5, 4.0);
  EXPECT_EQ(t["grid_mm"].get<std::vector<double>>(), grid);
  EXPECT_TRUE(t["complete"].get<bool>());
  std::vector<double> scanned;
  for (const json& run : t["runs"]) scanned.push_back(run["diameter_mm"].get<double>());
  EXPECT_EQ(scanned, grid);

  // The fit is the one of every distinct run at the velocity, the search's and the grid's.
  std::vector<TransitionPoint> points;
  std::set<std::int64_t> ids;
  for (const json* runs : {&v["evaluations"], &t["runs"]})
    for (const json& run : *runs) {
      if (run["status"] != "ok" || !ids.insert(run["run_id"].get<std::int64_t>()).second) continue;
      points.push_back({run["diameter_mm"].get<double>(), run["outcome"] != "no_failure"});
    }
  const FailureTransition expected = fit_failure_transition(points);
  EXPECT_EQ(t["fit"], to_json(expected));
  ASSERT_TRUE(expected.d50_mm);
  EXPECT_GT(*expected.d50_mm, grid.front());
  EXPECT_LT(*expected.d50_mm, grid.back());
  const bool low_holds = t["runs"].front()["outcome"] == "no_failure",
             high_fails = t["runs"].back()["outcome"] != "no_failure";
  EXPECT_EQ(t["covers_transition"], low_holds && high_fails);

  // Linked in the store, each grid run at the campaign's one shield mesh; the search's runs were
  // reused, only grid diameters the search had not run were simulated.
  RunStore store(db.string());
  const std::vector<ScanRun> links = store.scan_runs_of(doc["campaign_id"].get<std::int64_t>(), 3);
  ASSERT_EQ(links.size(), grid.size());
  for (const ScanRun& link : links) EXPECT_EQ(link.run.input["mesh"]["size_mm"], 1.0);
  std::ifstream err(dir / "scan.log.err");
  const std::string progress((std::istreambuf_iterator<char>(err)), {});
  std::size_t simulated = 0;
  for (std::size_t at = progress.find("->"); at != std::string::npos; at = progress.find("->", at + 2)) {
    const std::string line = progress.substr(at, progress.find('\n', at) - at);
    if (line.find("stored run reused") == std::string::npos) ++simulated;
  }
  std::set<double> searched;
  for (const json& e : v["evaluations"]) searched.insert(e["diameter_mm"].get<double>());
  const std::size_t new_points = std::count_if(grid.begin(), grid.end(), [&](double d) { return !searched.count(d); });
  EXPECT_EQ(simulated, new_points) << progress;
  std::ifstream table(dir / "scan.log");
  const std::string text((std::istreambuf_iterator<char>(table)), {});
  EXPECT_NE(text.find("transition scan: 7 diameters over d_c ± 20% per velocity"), std::string::npos) << text;

  // Again: the same campaign, every run found stored.
  ASSERT_EQ(run_hvi(args, dir / "again.log"), 0);
  EXPECT_EQ(ble_json(db, dir / "again.json")["velocities"], doc["velocities"]);
  std::ifstream again(dir / "again.log.err");
  const std::string replay((std::istreambuf_iterator<char>(again)), {});
  EXPECT_EQ(replay.find("->"), std::string::npos) << "a stored run was run again:\n" << replay;
  fs::remove_all(dir);
}

// Real shots: the shield mesh is the scene's for every shot, refined (once, from the bumper's
// thickness) only where the bumper would get fewer than 3 elements; the projectile by the rule.
namespace {
// An aluminium shot on a Whipple shield of the given bumper, standoff and wall.
RealShot aluminium_shot(double velocity_km_s, double bumper_mm, double standoff_mm, double wall_mm) {
  RealShot shot;
  shot.source = "test";
  shot.shot_id = "1";
  shot.projectile_material = "aa6061-t6";
  shot.projectile_density_g_cm3 = 2.7;
  shot.velocity_km_s = velocity_km_s;
  shot.standoff_mm = standoff_mm;
  shot.wall_thickness_mm = wall_mm;
  shot.bumper_thickness_mm = bumper_mm;
  return shot;
}
}  // namespace

TEST(RealShots, ShieldMeshFollowsTheBumperNotTheDiameter) {
  const json whipple = load_json_file(source_dir + "/configs/scenes/whipple.json");
  RealShot shot = aluminium_shot(7, 1.2, 100, 3.2);
  for (const double d : {0.8, 4.0}) {
    shot.diameter_mm = d;
    const json scene = real_shot_scene(whipple, shot);
    EXPECT_DOUBLE_EQ(scene["mesh"]["size_mm"].get<double>(), 0.25) << d;
    EXPECT_NEAR(scene["mesh"]["projectile_size_mm"].get<double>(), std::min(0.25, d / 8), 1e-12) << d;
  }
  shot.bumper_thickness_mm = 0.6;  // 0.25 mm would give 2.4 elements through it
  for (const double d : {0.8, 4.0}) {
    shot.diameter_mm = d;
    const json scene = real_shot_scene(whipple, shot);
    EXPECT_DOUBLE_EQ(scene["mesh"]["size_mm"].get<double>(), 0.2) << d;
    EXPECT_NEAR(scene["mesh"]["projectile_size_mm"].get<double>(), std::min(0.2, d / 8), 1e-12) << d;
  }
}

// An oblique real shot becomes a 3D scene at the shot's angle (issue 15).
TEST(RealShots, AnObliqueShotRunsIn3D) {
  const json whipple = load_json_file(source_dir + "/configs/scenes/whipple.json");
  RealShot shot = aluminium_shot(5, 0.8, 60, 0.8);
  shot.diameter_mm = 5;
  shot.angle_deg = 45;
  const json scene = real_shot_scene(whipple, shot);
  EXPECT_EQ(scene["projectile"]["obliquity_deg"], 45);
  EXPECT_EQ(scene["formulation"], "3d");
  const Scene s = scene_from_json(scene, "shot");
  EXPECT_EQ(s.formulation, Formulation::three_d);
  shot.angle_deg = 0;
  EXPECT_FALSE(real_shot_scene(whipple, shot)["projectile"].contains("obliquity_deg"));
}

// A stored campaign is resumed only by the solver build that made its steps (campaign/run_key.hpp):
// after a solver change the same document starts a new campaign, and the old one stays.
TEST(CampaignStore, ACampaignMadeByAnotherSolverBuildIsNotResumed) {
  const fs::path dir = scratch("solver_build");
  RunStore store((dir / "hvi.db").string());
  const CampaignSpec spec = load_campaign(monolithic_campaign, small_campaign);
  const std::int64_t id = create_or_find_campaign(store, spec);
  // A held run, as a solver build would store it.
  const auto stored_run = [](const json& scene, const std::string& build) {
    NewRun run;
    run.input = self_contained_scene(scene);
    run.key = run_key(run.input, build);
    run.solver_version = build;
    run.outcome = "no_failure";
    run.result = {{"status", "ok"}, {"outcome", "no_failure"}, {"stop_reason", "wall_settled"}, {"wall_s", 1.0}};
    run.wall_s = 1.0;
    return run;
  };
  // A step made by this build: the same campaign is found again.
  const json scene = campaign_run_scene(spec, 3, 1.0);
  const StoredRun ours = store.put_run(stored_run(scene, solver_build()));
  EXPECT_EQ(store.find_run(define_run(scene).key)->id, ours.id);
  store.link_run(id, 3, 0, 1.0, ours.id);
  EXPECT_EQ(create_or_find_campaign(store, spec), id);
  // A step another build made (an older binary on the same file): its run has another key, so this
  // build does not reuse it, and the campaign is not resumed.
  const json scene2 = campaign_run_scene(spec, 3, 2.0);
  const StoredRun theirs = store.put_run(stored_run(scene2, "0.0.9+0123456789abcdef"));
  EXPECT_FALSE(store.find_run(define_run(scene2).key));
  store.link_run(id, 3, 1, 2.0, theirs.id);
  EXPECT_EQ(store.solver_builds_of(id), (std::vector<std::string>{"0.0.9+0123456789abcdef", solver_build()}));
  const std::int64_t fresh = create_or_find_campaign(store, spec);
  EXPECT_NE(fresh, id);
  EXPECT_EQ(create_or_find_campaign(store, spec), fresh);  // and that one is this build's from now on
  EXPECT_EQ(store.list_campaigns().size(), 2u);
  fs::remove_all(dir);
}

// kill -9 in the middle of a campaign; the same command resumes it. Compared with an uninterrupted
// campaign in another store: the same steps in the same order, every run stored once, the same
// curve.
TEST(CampaignEndToEnd, ResumesAfterKillWithNoLostOrDuplicatedRuns) {
  const fs::path ref_dir = scratch("reference"), dir = scratch("killed");
  const fs::path ref_db = ref_dir / "hvi.db", db = dir / "hvi.db";
  ASSERT_EQ(run_hvi(campaign_args(ref_db), ref_dir / "campaign.log"), 0);
  const json reference = ble_json(ref_db, ref_dir / "ble.json");

  const pid_t pid = spawn_hvi(campaign_args(db), dir / "campaign.log");
  ASSERT_GT(pid, 0);
  // Kill once at least two steps are linked (and the campaign is not finished).
  bool killed = false;
  for (int i = 0; i < 600 && !killed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!fs::exists(db)) continue;
    try {
      RunStore store(db.string(), std::chrono::milliseconds(200));
      int linked = 0;
      for (const VelocityResult& v : store.velocities_of(1))
        linked += static_cast<int>(store.runs_of(1, v.velocity_km_s).size());
      if (linked >= 2) {
        kill(pid, SIGKILL);
        killed = true;
      }
    } catch (const std::exception&) {}
  }
  const int status = wait_exit(pid);
  ASSERT_TRUE(killed) << "the campaign ended (status " << status << ") before two steps were stored";
  {
    RunStore store(db.string());
    ASSERT_EQ(to_string(store.get_campaign(1)->state), "running");  // interrupted, not finished
  }
  ASSERT_EQ(run_hvi(campaign_args(db), dir / "resume.log"), 0);
  const json resumed = ble_json(db, dir / "ble.json");
  EXPECT_EQ(resumed["campaign_id"], 1);
  ASSERT_EQ(resumed["velocities"].size(), reference["velocities"].size());
  for (std::size_t i = 0; i < resumed["velocities"].size(); ++i) {
    const json& a = resumed["velocities"][i];
    const json& b = reference["velocities"][i];
    EXPECT_EQ(a["d_c_mm"], b["d_c_mm"]);
    EXPECT_EQ(a["d_no_fail_mm"], b["d_no_fail_mm"]);
    EXPECT_EQ(a["d_fail_mm"], b["d_fail_mm"]);
    EXPECT_EQ(a["runs"], b["runs"]);
  }
  const StoreCensus got = census(db, 1), want = census(ref_db, 1);
  EXPECT_EQ(got.runs, want.runs);
  for (const auto& [v, steps] : want.steps) {
    const auto& mine = got.steps.at(v);
    ASSERT_EQ(mine.size(), steps.size()) << v;
    for (std::size_t k = 0; k < steps.size(); ++k) {
      EXPECT_EQ(mine[k].sequence, static_cast<int>(k));
      EXPECT_EQ(mine[k].diameter_mm, steps[k].diameter_mm);
      EXPECT_EQ(mine[k].run.input_hash, steps[k].run.input_hash);
    }
  }
  // Nothing stored twice: every stored run is linked once per step, and each hash is one row.
  RunStore store(db.string());
  std::set<std::string> hashes;
  for (const auto& [v, steps] : got.steps)
    for (const CampaignRun& r : steps) hashes.insert(r.run.input_hash);
  EXPECT_EQ(static_cast<int>(hashes.size()), got.runs);
}

TEST(CampaignCli, BadInputExitsTwoNamingTheFieldAndWritesNothing) {
  const fs::path dir = scratch("cli");
  const fs::path db = dir / "hvi.db";
  EXPECT_EQ(run_hvi({"campaign", monolithic_campaign, "--db", db.string(), "--set", "tolerance_mm=-1"}, dir / "a.log"),
            2);
  std::ifstream err(dir / "a.log.err");
  const std::string text((std::istreambuf_iterator<char>(err)), {});
  EXPECT_NE(text.find("tolerance_mm"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(db));
  EXPECT_EQ(run_hvi({"campaign", monolithic_campaign, "--jobs", "0"}, dir / "b.log"), 2);
  EXPECT_EQ(run_hvi({"ble", "--db", (dir / "none.db").string()}, dir / "c.log"), 2);
  EXPECT_FALSE(fs::exists(dir / "none.db"));
  // A shot the file does not have is refused by name before anything runs.
  EXPECT_EQ(run_hvi({"validate", "whipple", "--oblique", "--shot", "NO-SUCH-SHOT", "--out", (dir / "v").string()},
                    dir / "d.log"),
            2);
  std::ifstream shot_log(dir / "d.log.err");
  const std::string shot_text((std::istreambuf_iterator<char>(shot_log)), std::istreambuf_iterator<char>());
  EXPECT_NE(shot_text.find("--shot: no shot NO-SUCH-SHOT in whipple_oblique_dev.csv"), std::string::npos) << shot_text;
  EXPECT_FALSE(fs::exists(dir / "v"));
}

// `hvi validate whipple` cut short to its first shot: the table and the JSON agree with each other
// and with the shot file (the full 99-shot comparison is a command, not a test: see the README).
TEST(CampaignCli, ValidateWhippleCutShortScoresItsShot) {
  const fs::path dir = scratch("validate_whipple");
  ASSERT_EQ(
      run_hvi({"validate", "whipple", "--limit", "1", "--jobs", "1", "--out", dir.string(), "--json"}, dir / "v.json"),
      0);
  const json doc = json::parse(std::ifstream(dir / "v.json"));
  ASSERT_EQ(doc["shots"].size(), 1u);
  const json& shot = doc["shots"][0];
  // The first row of reference/whipple_experiments_dev.csv: AFML-TR-67-324 shot 2040, NP.
  EXPECT_EQ(shot["shot"], "2040");
  EXPECT_EQ(shot["experiment"], "NP");
  EXPECT_NEAR(shot["velocity_km_s"].get<double>(), 7.33, 1e-12);
  EXPECT_NEAR(shot["wall_mm"].get<double>(), 5.72, 1e-9);
  EXPECT_EQ(shot["status"], "ok");
  const std::set<std::string> outcomes = {"perforation", "spall", "no_failure"};
  EXPECT_TRUE(outcomes.count(shot["outcome"].get<std::string>())) << shot.dump();
  // SPEC §5: failure is perforation or spall, scored against the experiment's P.
  EXPECT_EQ(shot["ours"], shot["outcome"] == "no_failure" ? "NP" : "P");
  // The outcome's evidence travels with the row: none for no_failure, the criterion that decided
  // otherwise (and for spall the detached mass) for the others.
  if (shot["outcome"] == "no_failure") {
    EXPECT_TRUE(shot["evidence"].is_null()) << shot.dump();
  } else {
    ASSERT_TRUE(shot["evidence"].is_object()) << shot.dump();
    EXPECT_FALSE(shot["evidence"]["criterion"].get<std::string>().empty());
    if (shot["outcome"] == "spall") {
      EXPECT_GT(shot["evidence"]["mass_g"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(doc["scored"], 1);
  EXPECT_EQ(doc["ours_right"].get<int>(), shot["ours"] == shot["experiment"] ? 1 : 0);
  EXPECT_EQ(doc["ours_right_perforation_only"].get<int>(), shot["outcome"] == "perforation" ? 0 : 1);
  EXPECT_EQ(doc["by_kind"]["NP"][shot["outcome"].get<std::string>()], 1);
  EXPECT_EQ(doc["equation_right"], 1);  // the handbook holds this shot (NP) too
  EXPECT_TRUE(fs::exists(dir / "whipple.md"));
}

// Real shots scored by P(fail) (campaign/real_shots_scan.hpp): the grid around a shot's diameter
// keeps everything else the shot's and has the shot itself at its middle; the fit of its verdicts
// gives P(fail) at the shot's diameter; the report's scores follow from those.
namespace {
RealShotResult verdict(const RealShot& shot, double d, Outcome outcome) {
  RealShotResult r;
  r.shot = shot;
  r.shot.diameter_mm = d;
  r.status = outcome == Outcome::error ? RunStatus::error : RunStatus::ok;
  r.outcome = outcome;
  return r;
}
}  // namespace

TEST(RealShots, ScanAroundAShotFitsItsVerdictsAndScoresByPFail) {
  RealShot shot = aluminium_shot(6.5, 1.0, 50.8, 2.0);
  shot.diameter_mm = 3.18;
  shot.perforated = true;
  const TransitionScanParams params{5, 20};
  const std::vector<RealShot> variants = real_shot_scan_variants(shot, params);
  ASSERT_EQ(variants.size(), 5u);
  EXPECT_EQ(variants[2].diameter_mm, 3.18);  // the shot itself: the plain validation's run and key
  EXPECT_NEAR(variants[0].diameter_mm, 0.8 * 3.18, 1e-4);
  EXPECT_NEAR(variants[4].diameter_mm, 1.2 * 3.18, 1e-4);
  for (const RealShot& v : variants) {
    EXPECT_EQ(v.velocity_km_s, shot.velocity_km_s);
    EXPECT_EQ(v.standoff_mm, shot.standoff_mm);
    EXPECT_EQ(v.wall_thickness_mm, shot.wall_thickness_mm);
    EXPECT_EQ(v.perforated, shot.perforated);
  }

  RealShot held = shot;
  held.shot_id = "2";
  held.perforated = false;
  RealShot mixed = shot;
  mixed.shot_id = "3";
  const auto grid = [&](const RealShot& s, std::vector<Outcome> outcomes) {
    std::vector<RealShotResult> out;
    const std::vector<RealShot> v = real_shot_scan_variants(s, params);
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(verdict(s, v[i].diameter_mm, outcomes[i]));
    return out;
  };
  using O = Outcome;
  std::vector<RealShotResult> results =
      grid(shot, {O::no_failure, O::no_failure, O::perforation, O::spall, O::perforation});
  for (const RealShotResult& r : grid(held, {O::no_failure, O::error, O::no_failure, O::no_failure, O::no_failure}))
    results.push_back(r);
  for (const RealShotResult& r :
       grid(mixed, {O::no_failure, O::perforation, O::no_failure, O::perforation, O::perforation}))
    results.push_back(r);
  const std::vector<RealShotScan> scans = score_real_shot_scans({shot, held, mixed}, results, params);
  ASSERT_EQ(scans.size(), 3u);
  // A step between the 2nd and 3rd diameters: the shot lies on the failing side.
  EXPECT_TRUE(scans[0].fit.step);
  EXPECT_EQ(scans[0].p_fail, 1.0);
  // Every run with an outcome held (the error is left out): P = 0.
  EXPECT_EQ(scans[1].fit.runs, 4);
  EXPECT_EQ(scans[1].p_fail, 0.0);
  // Mixed verdicts: the logistic's P at the shot's diameter, which holds in its own run.
  ASSERT_TRUE(scans[2].p_fail);
  EXPECT_EQ(*scans[2].p_fail, failure_probability(scans[2].fit, 3.18));
  EXPECT_GT(*scans[2].p_fail, 0.5);  // three failures of five, two of them above the shot
  EXPECT_LT(*scans[2].p_fail, 1.0);

  const RealShotsReport report = real_shots_scan_report(scans, params, 1.0, 1, {});
  const json& doc = report.document;
  EXPECT_EQ(doc["ours_called"], 3);
  EXPECT_EQ(doc["ours_right"], 3);  // P, NP, P against P, NP, P
  EXPECT_EQ(doc["single_run_scored"], 3);
  EXPECT_EQ(doc["single_run_right"], 2);  // the mixed shot's own run held
  EXPECT_EQ(doc["errors"], 1);
  const double p = *scans[2].p_fail;
  EXPECT_NEAR(doc["brier_ours"].get<double>(), (1 - p) * (1 - p) / 3, 1e-12);
  const int eq_wrong = (empirical_predicts_failure(shot) != true) + (empirical_predicts_failure(held) != false) +
                       (empirical_predicts_failure(mixed) != true);
  EXPECT_NEAR(doc["brier_equation"].get<double>(), eq_wrong / 3.0, 1e-12);
  EXPECT_EQ(doc["shots"][2]["single_run"], "NP");
  EXPECT_NE(report.markdown.find(".F[.]FF"), std::string::npos) << report.markdown;
}

// hvi validate whipple --transition-scan end to end on one shot (coarse, seconds): its grid runs
// stored, the shot's own run among them, reused by the plain validation of the same shot.
TEST(CampaignCli, ValidateWhippleTransitionScanScoresAShotByPFail) {
  const fs::path dir = scratch("validate_scan");
  const std::string db = (dir / "v.db").string();
  const std::vector<std::string> common = {"validate", "whipple",    "--shot", "2053",  "--jobs",
                                           "2",        "--db",       db,       "--set", "mesh.size_mm=1",
                                           "--out",    dir.string(), "--json"};
  std::vector<std::string> scan = common;
  scan.insert(scan.end(), {"--transition-scan", "--scan-points", "3"});
  ASSERT_EQ(run_hvi(scan, dir / "scan.json"), 0);
  const json doc = json::parse(std::ifstream(dir / "scan.json"));
  ASSERT_EQ(doc["shots"].size(), 1u);
  const json& shot = doc["shots"][0];
  EXPECT_EQ(shot["shot"], "2053");
  ASSERT_EQ(shot["grid"].size(), 3u);
  EXPECT_EQ(shot["grid"][1]["diameter_mm"], shot["diameter_mm"]);
  ASSERT_TRUE(shot["p_fail"].is_number()) << shot.dump(2);
  const double p = shot["p_fail"].get<double>();
  if (p != 0.5) {
    EXPECT_EQ(shot["ours"], p > 0.5 ? "P" : "NP");
  }
  EXPECT_EQ(shot["single_run"], shot["grid"][1]["outcome"] == "no_failure" ? "NP" : "P");
  EXPECT_TRUE(fs::exists(dir / "whipple_scan.md"));
  // The plain validation of the same shot finds its run stored (the grid's middle point).
  ASSERT_EQ(run_hvi(common, dir / "plain.json"), 0);
  const json plain = json::parse(std::ifstream(dir / "plain.json"));
  EXPECT_EQ(plain["shots"][0]["outcome"], shot["grid"][1]["outcome"]);
  std::ifstream err(dir / "plain.json.err");
  const std::string progress((std::istreambuf_iterator<char>(err)), {});
  EXPECT_NE(progress.find(", stored)"), std::string::npos) << progress;
}

// The run key (campaign/run_key.hpp) covers the scene, the material data it uses and the solver
// build: editing a material file or changing the solver gives another key, so the stored run is
// not reused.
TEST(RunKey, FollowsTheMaterialFileAndTheSolverBuild) {
  const json scene = {{"name", "whipple"},
                      {"projectile", {{"diameter_mm", 1.0}, {"velocity_km_s", 6.5}}},
                      {"target", {{"thickness_mm", 1}, {"material", "aa6061-t6"}}}};
  const json inlined = self_contained_scene(scene);
  EXPECT_EQ(inlined["target"]["material"]["density_kg_m3"], 2700);
  const std::string key = run_key(inlined, "0.1.0+a");
  EXPECT_EQ(key.size(), 64u);
  EXPECT_EQ(run_key(self_contained_scene(scene), "0.1.0+a"), key);
  EXPECT_NE(run_key(inlined, "0.1.0+b"), key);
  json other = scene;
  other["projectile"]["diameter_mm"] = 1.01;
  EXPECT_NE(run_key(self_contained_scene(other), "0.1.0+a"), key);
  // The same scene against a configs directory whose aa6061-t6 has another Wc, then none.
  const fs::path configs = scratch("run_key_configs");
  fs::create_directories(configs / "materials");
  json edited = inlined["target"]["material"];
  edited["failure"]["cockcroft_latham_wc_mpa"] = 300;
  std::ofstream(configs / "materials" / "aa6061-t6.json") << edited.dump(1);
  const char* before = std::getenv("HVI_CONFIG_DIR");
  const std::string saved = before ? before : "";
  ::setenv("HVI_CONFIG_DIR", configs.c_str(), 1);
  const std::string edited_key = run_key(self_contained_scene(scene), "0.1.0+a");
  fs::remove(configs / "materials" / "aa6061-t6.json");
  const json missing = self_contained_scene(scene);  // no such file: the name stays, still a key
  if (before) ::setenv("HVI_CONFIG_DIR", saved.c_str(), 1);
  else ::unsetenv("HVI_CONFIG_DIR");
  EXPECT_EQ(missing["target"]["material"], "aa6061-t6");
  const std::string missing_key = run_key(missing, "0.1.0+a");
  EXPECT_NE(edited_key, key);
  EXPECT_NE(missing_key, key);
  EXPECT_NE(missing_key, edited_key);
  EXPECT_EQ(run_key(self_contained_scene(scene), "0.1.0+a"), key);  // the real file again
  fs::remove_all(configs);
}

// The self-contained scene runs the same physics: every material parses to the same doubles as
// the file it came from, also after the round trip through the store's canonical JSON text.
TEST(RunKey, InlineMaterialsParseToTheFilesDoubles) {
  const json scene = resolved_scene_json(std::string(HVI_SOURCE_DIR) + "/configs/scenes/whipple.json", {});
  const json inlined = json::parse(canonical_json(self_contained_scene(scene)));
  EXPECT_TRUE(inlined["bumper"]["material"].is_object());
  const Scene by_name = scene_from_json(scene, "whipple"), by_value = scene_from_json(inlined, "whipple");
  ASSERT_EQ(by_name.parts.size(), by_value.parts.size());
  for (std::size_t i = 0; i < by_name.parts.size(); ++i) {
    const Material& a = by_name.parts[i].material;
    const Material& b = by_value.parts[i].material;
    EXPECT_EQ(a.name, b.name);
    // Everything after the name is doubles: compared bit for bit.
    const auto bytes = [](const Material& m) {
      const char* first = reinterpret_cast<const char*>(&m.density);
      return std::string(first, reinterpret_cast<const char*>(&m) + sizeof(Material) - first);
    };
    EXPECT_EQ(bytes(a), bytes(b)) << by_name.parts[i].name;
  }
}

// Issue 14: only the first velocity's runs were checked; a later velocity whose end-time rule
// broke time.end_us ran as errors, reported as anomalies, and the command exited 0. Every
// velocity is now checked before the first run: exit 2, naming the velocity, nothing stored.
TEST(CampaignSpec, EveryVelocityIsCheckedBeforeTheFirstRun) {
  // The Whipple's 100 mm standoff at 0.001 km/s: 100 / (0.5 x 0.001) = 2e5 us > end_us's 1e5.
  for (const auto& [velocities, field] :
       std::vector<std::pair<std::string, std::string>>{{"velocities_km_s=[3,7,0.001]", "velocities_km_s[2]"},
                                                        {"velocities_km_s=[0.001,3]", "velocities_km_s[0]"}}) {
    try {
      load_campaign(whipple_campaign, {velocities});
      ADD_FAILURE() << velocities << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field, field) << e.what();
      EXPECT_NE(std::string(e.what()).find("shield.time.end_us (set by the end-time rule"), std::string::npos)
          << e.what();
    }
  }
  // A shield problem is still the shield's, named by its own field.
  EXPECT_EQ(config_error_field({"velocities_km_s=[3,7]", "shield.target.radius_mm=-1"}), "shield.target.radius_mm");

  const fs::path dir = scratch("late_velocity");
  const fs::path db = dir / "hvi.db";
  EXPECT_EQ(run_hvi({"campaign", whipple_campaign, "--db", db.string(), "--out", (dir / "out").string(), "--set",
                     "velocities_km_s=[3,7,0.001]"},
                    dir / "log"),
            2);
  EXPECT_FALSE(fs::exists(db));  // nothing run, nothing stored
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::ifstream err(dir / "log.err");
  const std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("velocities_km_s[2]: at 0.001 km/s"), std::string::npos) << message;
  fs::remove_all(dir);
}
