// The coupling step (coupler/scheme/time_step.hpp): Eq. 23's minimum, the structure's
// subcycling, the max_dt cap, and a run that ends exactly at its end time. Exact properties.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "coupler/scheme/time_step.hpp"

namespace {

using mpsfem::config::Coupling;
using mpsfem::scheme::decide_step;

TEST(TimeStep, MinimumRuleIsEquation23) {
  // dt = min(dt_f, dt_s), whichever is the smaller, and never subcycles.
  auto d = decide_step(4e-4, 2.3e-5, 1.0, 1.0, Coupling::MINIMUM);
  EXPECT_DOUBLE_EQ(d.dt, 2.3e-5);
  EXPECT_EQ(d.subcycles, 1u);
  d = decide_step(1e-4, 3e-4, 1.0, 1.0, Coupling::MINIMUM);
  EXPECT_DOUBLE_EQ(d.dt, 1e-4);
  EXPECT_EQ(d.subcycles, 1u);
}

TEST(TimeStep, SubcyclingTakesTheFluidStepAndEnoughStructureSubsteps) {
  // The E = 0.1 GPa shell of the coarse case: fluid 4e-4 s, structure 2.3e-5 s: 18 substeps.
  const auto d = decide_step(4e-4, 2.3e-5, 1.0, 1.0, Coupling::SUBCYCLE);
  EXPECT_DOUBLE_EQ(d.dt, 4e-4);
  EXPECT_EQ(d.subcycles, 18u);
  EXPECT_LE(d.dt / d.subcycles, 2.3e-5);        // each substep within its limit
  EXPECT_GT(d.dt / (d.subcycles - 1), 2.3e-5);  // and no more of them than needed
  EXPECT_EQ(decide_step(1e-4, 1e-4, 1.0, 1.0, Coupling::SUBCYCLE).subcycles, 1u);  // exact ratio
  EXPECT_EQ(decide_step(1e-4, 1.0, 1.0, 1.0, Coupling::SUBCYCLE).subcycles, 1u);   // stiff fluid
}

TEST(TimeStep, MaxDtCapsBothRules) {
  for (const auto rule : {Coupling::MINIMUM, Coupling::SUBCYCLE}) {
    const auto d = decide_step(1e-2, 1e-2, 1e-4, 1.0, rule);
    EXPECT_DOUBLE_EQ(d.dt, 1e-4) << rule;
    EXPECT_EQ(d.subcycles, 1u) << rule;
  }
}

// The steps of a run to `end` at a limit of `dt`, as the coupler takes them.
std::vector<double> steps_to(double end, double dt) {
  std::vector<double> steps;
  for (double t = 0.0; end - t > 1e-9 * end;) {
    steps.push_back(decide_step(dt, 1.0, 1.0, end - t, Coupling::SUBCYCLE).dt);
    t += steps.back();
  }
  return steps;
}

TEST(TimeStep, RunEndsExactlyWithoutASliverOfAStep) {
  // 0.01015 s at a limit of 1e-4 s: two steps of the limit while more than a hundred are left,
  // then a hundred equal ones of 0.00995 / 100, not a hundred and a sliver of 5e-5 s.
  const auto steps = steps_to(0.01015, 1e-4);
  ASSERT_EQ(steps.size(), 102u);
  EXPECT_DOUBLE_EQ(steps[0], 1e-4);
  EXPECT_DOUBLE_EQ(steps[1], 1e-4);
  for (std::size_t k = 2; k < steps.size(); ++k) EXPECT_NEAR(steps[k], 9.95e-5, 1e-15);
  // Less time left than a step: the step is what is left.
  EXPECT_DOUBLE_EQ(decide_step(1e-3, 1.0, 1.0, 3e-4, Coupling::MINIMUM).dt, 3e-4);
  // A limit that divides the time to go (to round-off) keeps its value to the last step.
  for (double dt : steps_to(0.03, 1e-4)) EXPECT_NEAR(dt, 1e-4, 1e-15);
}

TEST(TimeStep, StepsDoNotDependOnTheEndTime) {
  // A run to 0.1 s takes the steps of the run to 0.0301 s up to that one's last hundred.
  const auto shorter = steps_to(0.0301, 7e-5), longer = steps_to(0.1, 7e-5);
  ASSERT_GT(shorter.size(), 100u);
  for (std::size_t k = 0; k + 100 < shorter.size(); ++k) EXPECT_EQ(shorter[k], longer[k]) << k;
}

TEST(TimeStep, SubcyclesFollowTheFittedStep) {
  // The structure covers the fitted step (0.0019 / 2 = 9.5e-4 s: 3.96 limits of 2.4e-4 s, so
  // 4 substeps), not the fluid's raw 1e-3 s (which would need 5).
  const auto d = decide_step(1e-3, 2.4e-4, 1.0, 0.0019, Coupling::SUBCYCLE);
  EXPECT_DOUBLE_EQ(d.dt, 9.5e-4);
  EXPECT_EQ(d.subcycles, 4u);
  EXPECT_LE(d.dt / d.subcycles, 2.4e-4);
}

}  // namespace
