// Time-step control (solver/time_step_control.hpp): which constraint sets the step, and how far
// the steps fall below the elements' own (issue 13's aim: within 1.5x).
#include <gtest/gtest.h>

#include "time_step_control.hpp"

using namespace hvi;

// The step is the smallest constraint, the elements' with the CFL safety, capped at twice the
// first; the choice names the constraint and keeps the elements' own step beside it.
TEST(TimeStepControl, SmallestConstraintWinsAndTheElementsStepIsKept) {
  const TimeStepParams params{0.5, 1e-3};
  StepChoice c = next_time_step({10e-9, 4e-9, 8e-9}, 5e-9, params);  // elements 5 ns, solid contact 4 ns
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.dt, 4e-9);
  EXPECT_EQ(c.dt_elements, 5e-9);
  EXPECT_EQ(c.limited_by, StepLimiter::solid_contact);
  c = next_time_step({100e-9, 1.0, 1.0}, 5e-9, params);  // the elements' 50 ns, capped at 2 x 5 ns
  EXPECT_EQ(c.dt, 10e-9);
  EXPECT_EQ(c.dt_elements, 10e-9);
  EXPECT_EQ(c.limited_by, StepLimiter::element);
}

// Ten steps at the elements' step and ten at half of it: the elements alone would have needed
// 10 + 5 = 15 steps for the same time, so 20 / 15 = 1.333 as many were taken; half the steps are
// within 1.5x, the worst is 2x.
TEST(TimeStepControl, RatioToTheElementsStepCountsTheExtraSteps) {
  StepRatioTally tally;
  EXPECT_EQ(tally.steps_ratio(), 1.0);
  StepChoice at, half;
  at.dt = at.dt_elements = 4e-9;
  half.dt = 2e-9;
  half.dt_elements = 4e-9;
  for (int k = 0; k < 10; ++k) {
    tally.add(at);
    tally.add(half);
  }
  EXPECT_NEAR(tally.steps_ratio(), 20.0 / 15.0, 1e-12);
  EXPECT_DOUBLE_EQ(tally.fraction_within_1_5(), 0.5);
  EXPECT_DOUBLE_EQ(tally.worst, 2.0);
}
