// The cost estimate of runs and campaigns (campaign/run_cost.hpp, issue 14): its counts against
// the mesher, its time step and steps against real small runs, and the server's budget refusing
// what is too much (422 naming the field) while accepting what is not.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "api_error.hpp"
#include "campaign_spec.hpp"
#include "json_document.hpp"
#include "mesher.hpp"
#include "request_validation.hpp"
#include "run_cost.hpp"
#include "scene_io.hpp"
#include "solver.hpp"

namespace {

using nlohmann::json;
using namespace std::chrono_literals;

const std::string configs = std::string(HVI_SOURCE_DIR) + "/configs";

hvi::Scene scene_with(const std::string& name, const std::vector<std::string>& overrides) {
  return hvi::load_scene(configs + "/scenes/" + name + ".json", overrides);
}

json scene_json(const std::string& name, const std::vector<std::string>& overrides) {
  return hvi::resolved_scene_json(configs + "/scenes/" + name + ".json", overrides);
}

// The run's own figures, output off.
hvi::RunResult run_small(hvi::Scene scene) {
  scene.output.hdf5 = scene.output.pictures = false;
  scene.time.snapshots.clear();
  return hvi::run(scene);
}

}  // namespace

// Elements and nodes as build_mesh makes them: exact for plates and blocks and a sphere of up to
// 64 block cells, within 1% for a larger sphere (the reference sphere scaled).
TEST(RunCost, ElementsAndNodesAreTheMeshers) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"sphere_on_plate", {}},
      {"sphere_on_plate", {"mesh.size_mm=0.5"}},
      {"sphere_on_plate", {"mesh.size_mm=0.05"}},  // 257 block cells: the scaled sphere
      {"sphere_on_plate", {"mesh.growth=1"}},
      {"sphere_on_plate", {"mesh.growth=1.5", "mesh.max_size_mm=5"}},
      {"sphere_on_plate", {"mesh.fine_radius_mm=40"}},  // the whole plate fine
      {"monolithic", {}},
      {"whipple", {}},
      {"whipple", {"mesh.projectile_size_mm=0.1", "projectile.diameter_mm=1.3"}},
      {"whipple", {"rear_wall.mesh_size_mm=0.125"}},  // one plate on its own mesh
  };
  for (const auto& [name, overrides] : cases) {
    const hvi::Scene scene = scene_with(name, overrides);
    const hvi::Mesh mesh = hvi::build_mesh(scene);
    const hvi::RunCost cost = hvi::estimate_run_cost(scene);
    const std::string what = name + (overrides.empty() ? "" : " " + overrides.front());
    EXPECT_NEAR(cost.elements, mesh.num_elems(), 0.01 * mesh.num_elems()) << what;
    EXPECT_NEAR(cost.nodes, mesh.num_nodes(), 0.01 * mesh.num_nodes()) << what;
    EXPECT_EQ(cost.particles_bound, cost.elements * scene.solver.particles_per_element) << what;
  }
  // A block scene: cells exactly.
  json blocks = {
      {"name", "bar"},
      {"blocks",
       {{{"name", "bar"}, {"material", "aa6061-t6"}, {"r_mm", {0, 1}}, {"z_mm", {0, 20}}, {"cells", {3, 60}}}}}};
  const hvi::RunCost bar = hvi::estimate_run_cost(hvi::scene_from_json(blocks));
  EXPECT_EQ(bar.elements, 180);
  EXPECT_EQ(bar.nodes, 4 * 61);
}

// The first step is the solver's: before contact the step does not change, so a run of a few
// steps shows it. Measured on this solver: 7.929 ns estimated and run at 0.25 mm, 0.928 / 0.920 ns
// at 0.03125 mm (docs/scene-format.md, "Cost").
TEST(RunCost, FirstStepIsTheSolversBeforeContact) {
  for (const char* size : {"mesh.size_mm=0.5", "mesh.size_mm=0.25"}) {
    const hvi::Scene scene = scene_with("sphere_on_plate", {size, "time.relative_to=start", "time.end_us=0.05",
                                                            "time.history_interval_us=0.05", "time.snapshots_us=[]"});
    const hvi::RunResult r = run_small(scene);
    const hvi::RunCost cost = hvi::estimate_run_cost(scene);
    EXPECT_NEAR(cost.first_dt_s, r.min_dt, 0.02 * r.min_dt) << size;
  }
}

// Steps over the whole span: within [0.25, 1.5] of the run's (measured 0.29-1.42 on runs at 0.3 and
// 7 km/s, docs/scene-format.md "Cost"); here two runs of a second or less.
TEST(RunCost, StepsAreWithinTheStatedFactorOfSmallRuns) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
      {"sphere_on_plate", {"mesh.size_mm=0.5", "time.snapshots_us=[]"}},  // 0.3 km/s
      {"monolithic",
       {"mesh.size_mm=0.5", "time.end_us=3", "classify.stop_when_decided=false", "time.snapshots_us=[]"}},  // 7 km/s
  };
  for (const auto& [name, overrides] : runs) {
    const hvi::Scene scene = scene_with(name, overrides);
    const hvi::RunResult r = run_small(scene);
    ASSERT_EQ(r.status, hvi::RunStatus::ok) << name << ": " << r.error;
    const hvi::RunCost cost = hvi::estimate_run_cost(scene);
    EXPECT_EQ(cost.elements, r.elements) << name;
    const double ratio = static_cast<double>(r.steps) / cost.steps;
    std::printf("%s: %ld steps run, %.0f estimated (ratio %.2f), %d elements\n", name.c_str(), r.steps, cost.steps,
                ratio, r.elements);
    EXPECT_GE(ratio, 0.25) << name;
    EXPECT_LE(ratio, 1.5) << name;
  }
}

// The 3D formulation (issue 15) is estimated on its own mesh: the hexahedra and nodes of the quarter
// or half model exactly, its first step (the hexahedra's smallest length), the work with a
// hexahedron's step worth four quads', and a scene too fine to mesh refused without being meshed.
TEST(RunCost, ThreeDimensionalRunsAreEstimatedOnTheirHexahedra) {
  for (const std::vector<std::string>& overrides :
       {std::vector<std::string>{"formulation=3d", "mesh.size_mm=1", "projectile.velocity_km_s=1",
                                 "time.snapshots_us=[]", "time.end_us=0.04", "time.relative_to=start"},
        std::vector<std::string>{"formulation=auto", "projectile.obliquity_deg=45", "mesh.size_mm=1",
                                 "projectile.velocity_km_s=1", "time.snapshots_us=[]", "time.end_us=0.04",
                                 "time.relative_to=start"}}) {
    const hvi::Scene scene = scene_with("whipple", overrides);
    ASSERT_EQ(scene.formulation, hvi::Formulation::three_d);
    const hvi::RunResult r = run_small(scene);
    ASSERT_EQ(r.status, hvi::RunStatus::ok) << r.error;
    const hvi::RunCost cost = hvi::estimate_run_cost(scene);
    const std::string what = overrides[0];
    EXPECT_EQ(cost.elements, r.elements) << what;
    EXPECT_EQ(cost.nodes, r.nodes) << what;
    // Before contact the step is the elements' (40 ns from the start the projectile still flies, and
    // at 1 km/s the contact's closing-speed guard, which neither estimate counts, does not bind).
    EXPECT_NEAR(cost.first_dt_s, r.min_dt, 0.02 * r.min_dt) << what;
    EXPECT_DOUBLE_EQ(cost.element_steps, 4.0 * cost.elements * cost.steps) << what;
  }
  // A 3D Whipple at 10 um would be about 1e10 hexahedra: refused by its estimate, not meshed.
  const auto start = std::chrono::steady_clock::now();
  const hvi::RunCost huge = hvi::estimate_run_cost(scene_with("whipple", {"formulation=3d", "mesh.size_mm=0.01"}));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  EXPECT_GT(huge.elements, 2e7);
  EXPECT_GT(huge.memory_bytes, 20e9);
}

TEST(RunCost, StockCampaignsAreWithinTheDefaultBudgetAndAHundredFineVelocitiesAreNot) {
  const hvi::CostBudget budget;
  for (const char* name : {"whipple", "monolithic"}) {
    const hvi::CampaignCost cost =
        hvi::estimate_campaign_cost(hvi::load_campaign(configs + "/campaigns/" + name + ".json"));
    EXPECT_EQ(cost.runs_bound, 14 * 12) << name;  // 5 probes + 7 bisections per velocity
    EXPECT_FALSE(hvi::over_budget(cost, budget)) << name << ": " << hvi::describe(cost);
  }
  std::string velocities = "velocities_km_s=[";
  for (int i = 0; i < 100; ++i) {
    if (i > 0) velocities += ",";
    velocities += std::to_string(0.5 + 0.1 * i);
  }
  const hvi::CampaignCost many = hvi::estimate_campaign_cost(
      hvi::load_campaign(configs + "/campaigns/whipple.json", {velocities + "]", "tolerance_mm=0.001"}));
  const std::optional<hvi::ConfigError> over = hvi::over_budget(many, budget);
  ASSERT_TRUE(over);
  EXPECT_EQ(over->field, "velocities_km_s");
}

// What the issue found accepted: mesh.size_mm=0.001 (4.75 GB within 25 s) and end_us=1e5 without
// the early stop (1.6 h of a worker); a campaign of 100 velocities at 0.001 mm. Each is refused by
// the request's validation with 422, naming the field and giving the estimate; ordinary work passes.
TEST(RunCost, ServerRefusesWorkAboveItsBudgetNamingTheField) {
  const auto status_of = [](const std::function<void()>& submit, std::string* field = nullptr,
                            std::string* message = nullptr) {
    try {
      submit();
    } catch (const hvi::server::ApiError& e) {
      if (field) *field = e.field;
      if (message) *message = e.what();
      return e.status;
    }
    return 202;
  };
  std::string field, message;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(status_of([] { hvi::server::run_request(scene_json("monolithic", {"mesh.size_mm=0.001"}).dump()); }, &field,
                      &message),
            422);
  EXPECT_EQ(field, "mesh.size_mm");
  EXPECT_NE(message.find("elements"), std::string::npos) << message;
  EXPECT_NE(message.find("--max-run-memory-mb"), std::string::npos) << message;
  EXPECT_EQ(status_of(
                [] {
                  hvi::server::run_request(
                      scene_json("monolithic", {"time.end_us=1e5", "classify.stop_when_decided=false"}).dump());
                },
                &field, &message),
            422);
  EXPECT_EQ(field, "time.end_us");
  EXPECT_NE(message.find("--max-run-cost"), std::string::npos) << message;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);  // refused from the estimate, nothing built

  // The stock scenes pass, and a budget set lower refuses them.
  for (const char* name : {"monolithic", "whipple", "sphere_on_plate"})
    EXPECT_EQ(status_of([&] { hvi::server::run_request(scene_json(name, {}).dump()); }), 202) << name;
  hvi::CostBudget tight;
  tight.max_run_element_steps = 1e6;
  EXPECT_EQ(status_of([&] { hvi::server::run_request(scene_json("monolithic", {}).dump(), tight); }, &field), 422);
  EXPECT_EQ(field, "mesh.size_mm");

  // Campaigns.
  json campaign = hvi::load_json_file(configs + "/campaigns/whipple.json");
  campaign["shield"] = "../scenes/whipple.json";
  EXPECT_EQ(status_of([&] { hvi::server::campaign_request(campaign.dump()); }), 202);
  json many = campaign;
  many["velocities_km_s"] = json::array();
  for (int i = 0; i < 100; ++i) many["velocities_km_s"].push_back(0.5 + 0.1 * i);
  many["tolerance_mm"] = 0.001;
  EXPECT_EQ(status_of([&] { hvi::server::campaign_request(many.dump()); }, &field), 422);
  EXPECT_EQ(field, "velocities_km_s");
  json fine = campaign;
  fine["shield_mesh_mm"] = 0.001;
  EXPECT_EQ(status_of([&] { hvi::server::campaign_request(fine.dump()); }, &field), 422);
  EXPECT_EQ(field, "shield_mesh_mm");
}

// The body is read by the one document reader: depth and duplicate keys refused as for files.
TEST(RunCost, ServerBodiesGoThroughTheDocumentReader) {
  std::string field;
  try {
    hvi::server::run_request(std::string(100000, '[') + std::string(100000, ']'));
    ADD_FAILURE() << "accepted";
  } catch (const hvi::server::ApiError& e) {
    EXPECT_EQ(e.status, 400);
    EXPECT_EQ(e.field, "body");
  }
  try {
    hvi::server::run_request(R"({"name": "a", "mesh": {"size_mm": 1, "size_mm": 0.001}})");
    ADD_FAILURE() << "accepted";
  } catch (const hvi::server::ApiError& e) {
    EXPECT_EQ(e.status, 400);
    EXPECT_EQ(e.field, "mesh.size_mm");
  }
}
