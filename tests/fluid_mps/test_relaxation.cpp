// fluid.divergence_relaxation_time: the projection's relaxation per unit time, alpha =
// min(1, dt / tau). At dt = tau / 4 it is the per-step relaxation 0.25 exactly (the same bits
// over 30 steps of the hydrostatic tank), and at other steps it scales with dt.
#include <gtest/gtest.h>

#include "tests/fluid_mps/run_fluid.hpp"

namespace {

using namespace mpsfem;

std::vector<double> pressures_after(config::Case cfg, const std::string& file, double dt,
                                    int steps) {
  mps::Solver s(cfg, mps::build_scene(cfg, file));
  for (int i = 0; i < steps; ++i) s.step(dt);
  return s.particles().p;
}

TEST(DivergenceRelaxationTime, IsThePerStepRelaxationAtTheMatchingStep) {
  const std::string file = mpsfem::testing::case_path("hydrostatic_tank");
  config::Case per_step = load_case(file);
  per_step.mutable_fluid()->set_divergence_relaxation(0.25);
  config::Case per_time = load_case(file);
  per_time.mutable_fluid()->clear_divergence_relaxation();
  const double dt = 1e-3;
  per_time.mutable_fluid()->set_divergence_relaxation_time(4 * dt);  // dt / tau = 0.25 exactly
  const std::vector<double> a = pressures_after(per_step, file, dt, 30);
  EXPECT_EQ(a, pressures_after(per_time, file, dt, 30));
  // At half the step the same tau relaxes by 0.125 a step: not the per-step 0.25 run.
  per_step.mutable_fluid()->set_divergence_relaxation(0.125);
  EXPECT_EQ(pressures_after(per_step, file, dt / 2, 30),
            pressures_after(per_time, file, dt / 2, 30));
  EXPECT_NE(pressures_after(per_time, file, dt / 2, 30), a);
}

}  // namespace
