// The stability suite (issue 6, item 3; ctest label "stability"): impacts at the edges of the
// solver's range. Each case (study/stability_cases.cpp, also run by `hvi study stability`) has a
// wall-time bound enforced inside the run (it is stopped there, so nothing hangs) and ends either
// `ok` with its energy error under its bound, or `error` with a reason; never a non-finite number in
// its output, never a physical outcome from a run that went unstable. Coarse meshes: the whole file
// runs in seconds.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "run_result_json.hpp"
#include "stability_cases.hpp"

using namespace hvi::study;

namespace {

// Runs a case and asserts its verdict; returns the run for case-specific checks.
StudyRun run_case(const std::string& id) {
  const StabilityCase& c = stability_case(id);
  StudyRun run = prepare_stability_run(c);
  EXPECT_GT(run.max_wall_s, 0.0) << "every case has a wall-time bound";
  execute(run);
  const StabilityVerdict v = judge_stability(c, run);
  std::string problems;
  for (const std::string& p : v.problems) problems += "\n  " + p;
  EXPECT_TRUE(v.pass) << id << ":" << problems;
  EXPECT_LT(run.wall_s, c.max_wall_s);
  ::testing::Test::RecordProperty("energy_error", std::to_string(run.result.energy_error));
  ::testing::Test::RecordProperty("wall_s", std::to_string(run.wall_s));
  return run;
}

}  // namespace

// The suite holds the issue's cases (and the energy-monitor check), each with its bounds.
TEST(Stability, SuiteCoversTheIssuesCases) {
  std::set<std::string> ids;
  for (const StabilityCase& c : stability_cases()) {
    ids.insert(c.id);
    EXPECT_GT(c.max_wall_s, 0.0) << c.id;
    EXPECT_GT(c.energy_bound, 0.0) << c.id;
    EXPECT_LE(c.energy_bound, 0.05) << c.id << ": never looser than the solver's own stop limit";
    EXPECT_FALSE(c.bound_note.empty()) << c.id;
  }
  for (const char* id : {"impact_14_km_s", "impact_20_km_s", "foil_0.1_mm", "projectile_7800_kg_m3",
                         "tiny_elements_graded", "tiny_elements_contact", "tiny_elements_contact_20_km_s",
                         "contact_penalty_2", "contact_penalty_4", "grazing_thin_bumper", "energy_monitor"})
    EXPECT_TRUE(ids.count(id)) << id;
}

TEST(Stability, Impact14KmS) {
  const StudyRun run = run_case("impact_14_km_s");
  EXPECT_EQ(run.result.status, hvi::RunStatus::ok);
  // At 14 km/s a 0.968 mm plate barely slows the sphere: the residual velocity stays near 90% of V.
  ASSERT_TRUE(run.result.measurements.residual_velocity_pct);
  EXPECT_GT(*run.result.measurements.residual_velocity_pct, 80.0);
  EXPECT_LE(*run.result.measurements.residual_velocity_pct, 100.0);
}

TEST(Stability, Impact20KmS) {
  const StudyRun run = run_case("impact_20_km_s");
  EXPECT_EQ(run.result.status, hvi::RunStatus::ok);
  // The fold/crush safeguards convert elements the shock wrecks instead of stopping the run.
  EXPECT_GT(run.result.converted_folded + run.result.converted_crushed, 0);
  ASSERT_TRUE(run.result.measurements.converted_pct);
  EXPECT_GT(*run.result.measurements.converted_pct, 90.0);
}

TEST(Stability, Foil01mm) {
  const StudyRun run = run_case("foil_0.1_mm");
  EXPECT_EQ(run.result.status, hvi::RunStatus::ok);
  // A 0.1 mm foil hardly slows a 9.53 mm sphere (t/D = 0.01): above 97% of V remains.
  ASSERT_TRUE(run.result.measurements.residual_velocity_pct);
  EXPECT_GT(*run.result.measurements.residual_velocity_pct, 97.0);
}

TEST(Stability, Projectile7800KgM3) {
  const StudyRun run = run_case("projectile_7800_kg_m3");
  EXPECT_EQ(run.result.status, hvi::RunStatus::ok);
  EXPECT_DOUBLE_EQ(run.scene.parts[0].material.density, 7800.0);
  EXPECT_DOUBLE_EQ(run.scene.parts[1].material.density, 2700.0);
}

TEST(Stability, TinyElementsGraded) {
  const StudyRun run = run_case("tiny_elements_graded");
  EXPECT_EQ(run.result.status, hvi::RunStatus::ok);
  // The step follows the tiny elements and never collapses: above the guard's 1e-3 of the first.
  EXPECT_GT(run.result.min_dt, 0.0);
}

TEST(Stability, TinyElementsContact) { EXPECT_EQ(run_case("tiny_elements_contact").result.status, hvi::RunStatus::ok); }

// Before the no-sound-speed conversion this run stopped at step 19 with "non-finite energy": a
// 0.05 mm element crushed to mu ~ 2 had a negative Mie-Grueneisen tangent, a NaN sound speed, and
// NaN hourglass forces on its nodes the next step. Since issue 12 the shock heats those elements
// past Tc first, so they convert by temperature before the safeguard is needed.
TEST(Stability, TinyElementsContact20KmS) {
  const StudyRun run = run_case("tiny_elements_contact_20_km_s");
  EXPECT_EQ(run.result.status, hvi::RunStatus::ok);
  EXPECT_GT(run.result.converted_elements, 0);
}

// Marginal (0.91 of the stability bound): either honest ending passes run_case; an error must name
// the contact and stop early, an ok run must balance its energy (asserted in run_case).
TEST(Stability, ContactPenalty2) {
  const StudyRun run = run_case("contact_penalty_2");
  if (run.result.status == hvi::RunStatus::error) {
    EXPECT_LT(run.result.steps, 2000);
  }
}

// At the explicit limit: an error must come within the first few hundred steps (the monitor does
// not let an unstable contact run on) and report no measurement; an ok run must balance its energy
// (run_case). Since issue 12 the shocked contact elements convert (spall limit, shock heating)
// before the solid contact's ringing grows, and the run ends ok.
TEST(Stability, ContactPenalty4StopsWithAReasonOrBalances) {
  const StudyRun run = run_case("contact_penalty_4");
  if (run.result.status == hvi::RunStatus::error) {
    EXPECT_EQ(run.result.stop_reason, hvi::StopReason::error);
    EXPECT_LT(run.result.steps, 1000);
    const nlohmann::json j = hvi::to_json(run.result);
    EXPECT_TRUE(j["measurements"]["residual_velocity_pct"].is_null());
  }
}

TEST(Stability, GrazingThinBumper) {
  const StudyRun run = run_case("grazing_thin_bumper");
  EXPECT_EQ(run.result.status, hvi::RunStatus::ok);
  // A 10 mm sphere through a 0.05 mm bumper reaches the 3.2 mm wall nearly intact: perforation.
  EXPECT_EQ(run.result.outcome, hvi::Outcome::perforation);
}

TEST(Stability, EnergyMonitorStopsARunPastItsLimit) {
  const StudyRun run = run_case("energy_monitor");
  EXPECT_EQ(run.result.status, hvi::RunStatus::error);
  EXPECT_NE(run.result.error.find("exceeds its limit 0.0002"), std::string::npos) << run.result.error;
  // It stopped at the first step past the limit: the error it reports is just above 0.02%.
  EXPECT_GT(run.result.energy_error, 0.0002);
  EXPECT_LT(run.result.energy_error, 0.0004);
}
