// The failure-transition fit (campaign/failure_transition.hpp): the logistic maximum-likelihood
// d50 and its interval against data whose answer is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bisection.hpp"
#include "config_error.hpp"
#include "failure_transition.hpp"
#include "transition_scan.hpp"

namespace hvi {
namespace {

// Verdicts drawn from a known logistic curve: the fit recovers d50 and s within their sampling
// error. For n runs spread evenly over a width W that holds the transition, the information on d50
// is sum p(1 - p) / s^2 = (n s / W) / s^2 (the logistic's integral of p(1 - p) is s), so its
// standard error is sqrt(W s / n): 0.042 mm here.
TEST(FailureTransition, RecoversTheCurveVerdictsWereDrawnFrom) {
  const double d50 = 5.5, s = 0.3;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<TransitionPoint> pts;
  for (int i = 0; i < 400; ++i) {
    const double d = 4.3 + 2.4 * (i % 40) / 39.0;
    pts.push_back({d, u(rng) < 1.0 / (1.0 + std::exp(-(d - d50) / s))});
  }
  const FailureTransition fit = fit_failure_transition(pts);
  ASSERT_TRUE(fit.d50_mm && fit.scale_mm && fit.d50_low_mm && fit.d50_high_mm);
  EXPECT_FALSE(fit.step);
  const double se = std::sqrt(2.4 * s / 400);
  EXPECT_NEAR(*fit.d50_mm, d50, 4 * se);
  EXPECT_NEAR(*fit.scale_mm, s, 0.08);
  // The 90% interval is about ±1.645 standard errors and contains the truth here.
  EXPECT_LT(*fit.d50_low_mm, d50);
  EXPECT_GT(*fit.d50_high_mm, d50);
  EXPECT_NEAR(*fit.d50_high_mm - *fit.d50_low_mm, 2 * 1.645 * se, 0.1 * 2 * 1.645 * se);
  EXPECT_NEAR(*fit.d90_mm - *fit.d10_mm, 2 * std::log(9.0) * *fit.scale_mm, 1e-12);
  EXPECT_GT(fit.reversals, 0);
}

// At the maximum the score vanishes: sum (y - p) = 0 and sum (y - p) d = 0.
TEST(FailureTransition, TheFitIsAStationaryPointOfTheLikelihood) {
  const std::vector<TransitionPoint> pts = {{4.0, false}, {4.5, false}, {5.0, true}, {5.2, false},
                                            {5.6, true},  {5.9, false}, {6.2, true}, {7.0, true}};
  const FailureTransition fit = fit_failure_transition(pts);
  ASSERT_TRUE(fit.d50_mm);
  double g0 = 0, g1 = 0;
  for (const TransitionPoint& p : pts) {
    const double r = (p.fails ? 1.0 : 0.0) - failure_probability(fit, p.diameter_mm);
    g0 += r;
    g1 += r * p.diameter_mm;
  }
  EXPECT_NEAR(g0, 0.0, 1e-9);
  EXPECT_NEAR(g1, 0.0, 1e-8);
  EXPECT_EQ(fit.reversals, 2);
  EXPECT_DOUBLE_EQ(*fit.mixed_from_mm, 5.0);
  EXPECT_DOUBLE_EQ(*fit.mixed_to_mm, 5.9);
  EXPECT_EQ(fit.failures, 4);
}

// Symmetric data give d50 at the centre of symmetry.
TEST(FailureTransition, SymmetricVerdictsPutD50AtTheirCentre) {
  const std::vector<TransitionPoint> pts = {{1, false}, {2, false}, {3, true}, {4, false},
                                            {5, true},  {6, false}, {7, true}, {8, true}};
  const FailureTransition fit = fit_failure_transition(pts);
  ASSERT_TRUE(fit.d50_mm);
  EXPECT_NEAR(*fit.d50_mm, 4.5, 1e-9);
}

TEST(FailureTransition, SeparatedVerdictsAreAStepAtTheEdge) {
  const FailureTransition fit = fit_failure_transition({{5.0, true}, {3.0, false}, {4.0, false}, {6.0, true}});
  EXPECT_TRUE(fit.step);
  EXPECT_DOUBLE_EQ(*fit.d50_mm, 4.5);
  EXPECT_DOUBLE_EQ(*fit.scale_mm, 0.0);
  EXPECT_DOUBLE_EQ(*fit.d50_low_mm, 4.0);
  EXPECT_DOUBLE_EQ(*fit.d50_high_mm, 5.0);
  EXPECT_FALSE(fit.mixed_from_mm);
  EXPECT_EQ(fit.reversals, 0);
  EXPECT_DOUBLE_EQ(failure_probability(fit, 4.4), 0.0);
  EXPECT_DOUBLE_EQ(failure_probability(fit, 4.6), 1.0);
}

TEST(FailureTransition, OneVerdictOnlyHasNoD50) {
  EXPECT_FALSE(fit_failure_transition({{3, false}, {4, false}}).d50_mm);
  EXPECT_FALSE(fit_failure_transition({{3, true}}).d50_mm);
  EXPECT_FALSE(fit_failure_transition({}).d50_mm);
  EXPECT_EQ(fit_failure_transition({{3, true}}).note, "every diameter failed");
}

// Failures only below holds: no diameter where failure becomes likely.
TEST(FailureTransition, FailureFallingWithDiameterHasNoD50) {
  const FailureTransition fit =
      fit_failure_transition({{1, true}, {2, true}, {3, false}, {4, true}, {5, false}, {6, false}});
  EXPECT_FALSE(fit.d50_mm);
  EXPECT_FALSE(fit.note.empty());
}

// One isolated failure among holds on both sides (the pinned monolithic grid at 0.125 mm, 0c96d6a):
// the likelihood is greatest for an almost flat curve whose 50 % point lies far outside the grid
// (it fitted 3e14 mm before this was caught), which locates nothing.
TEST(FailureTransition, AnIsolatedFailureLocatesNoD50) {
  const FailureTransition fit = fit_failure_transition(
      {{1.225, false}, {1.25, false}, {1.275, false}, {1.3, true}, {1.325, false}, {1.35, false}, {1.375, false}});
  EXPECT_FALSE(fit.d50_mm);
  EXPECT_FALSE(fit.scale_mm);
  EXPECT_NE(fit.note.find("outside the diameters run"), std::string::npos) << fit.note;
  EXPECT_EQ(fit.reversals, 1);
  EXPECT_EQ(fit.failures, 1);
}

// The campaign's transition-scan grid (campaign/transition_scan.hpp): n points evenly over
// d_c (1 ± w), on the 1e-4 mm diameter grid, clamped into the bracket, each once.
TEST(TransitionScan, GridIsEvenAroundDcOnTheDiameterGridInsideTheBracket) {
  const std::vector<double> grid = transition_scan_diameters({9, 20}, 5.0, 0.5, 10.0);
  ASSERT_EQ(grid.size(), 9u);
  EXPECT_DOUBLE_EQ(grid.front(), 4.0);
  EXPECT_DOUBLE_EQ(grid.back(), 6.0);
  EXPECT_DOUBLE_EQ(grid[4], 5.0);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_NEAR(grid[i], 4.0 + 0.25 * i, 1e-12);
    EXPECT_EQ(grid[i], on_diameter_grid(grid[i]));  // the bisection's own rounding: the same scene
  }
  // Clamped into the bracket; points that coincide after clamping count once.
  const std::vector<double> clamped = transition_scan_diameters({9, 50}, 1.0, 0.8, 10.0);
  EXPECT_DOUBLE_EQ(clamped.front(), 0.8);
  EXPECT_EQ(std::count(clamped.begin(), clamped.end(), 0.8), 1);
  EXPECT_EQ(clamped.size(), 7u);  // 0.5, 0.625 and 0.75 all clamp to 0.8
  EXPECT_TRUE(std::is_sorted(clamped.begin(), clamped.end()));
}

TEST(TransitionScan, DocumentFieldIsOffTrueOrAnObjectAndBadValuesNameTheField) {
  EXPECT_FALSE(transition_scan_from_json(nullptr));
  const nlohmann::json off = false, on = true, custom = {{"points", 5}, {"half_width_pct", 30}};
  EXPECT_FALSE(transition_scan_from_json(&off));
  ASSERT_TRUE(transition_scan_from_json(&on));
  EXPECT_EQ(transition_scan_from_json(&on)->points, 9);
  EXPECT_EQ(transition_scan_from_json(&custom)->points, 5);
  EXPECT_EQ(transition_scan_from_json(&custom)->half_width_pct, 30);
  const auto field = [](const nlohmann::json& value) -> std::string {
    try {
      transition_scan_from_json(&value);
    } catch (const ConfigError& e) {
      return e.field;
    }
    return "(accepted)";
  };
  EXPECT_EQ(field(nlohmann::json{{"points", 2}}), "transition_scan.points");
  EXPECT_EQ(field(nlohmann::json{{"half_width_pct", 0}}), "transition_scan.half_width_pct");
  EXPECT_EQ(field(nlohmann::json{{"pionts", 9}}), "transition_scan.pionts");
  EXPECT_EQ(field(nlohmann::json("wide")), "transition_scan");
}

}  // namespace
}  // namespace hvi
