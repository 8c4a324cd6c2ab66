// fluid.divergence_relaxation_time and density_relaxation_time: Eq. 8's two weights per unit time
// below their per-step ceilings, alpha = min(divergence_relaxation, dt / tau) and
// gamma = min(gamma, (dt / tau_n)^2). At the step where the times give the ceilings they are the
// per-step weights (the same pressures over 30 steps of the hydrostatic tank, to rounding); at
// half that step they follow dt and dt^2; at twice it they are the ceilings exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/fluid_mps/run_fluid.hpp"

namespace {

using namespace mpsfem;

std::vector<double> pressures_after(config::Case cfg, const std::string& file, double dt,
                                    int steps) {
  mps::Solver s(cfg, mps::build_scene(cfg, file));
  for (int i = 0; i < steps; ++i) s.step(dt);
  return s.particles().p;
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double largest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) largest = std::max(largest, std::abs(a[i] - b[i]));
  return largest;
}

TEST(RelaxationTime, IsThePerStepRelaxationAtTheMatchingStep) {
  const std::string file = mpsfem::testing::case_path("hydrostatic_tank");
  const config::Case per_time = load_case(file);  // the defaults
  config::Case per_step = per_time;
  per_step.mutable_fluid()->set_divergence_relaxation_time(0.0);
  per_step.mutable_fluid()->set_density_relaxation_time(0.0);
  // The times are in l0 / U, U = sqrt(2 g H) for this tank: the defaults (tau = 0.8, tau_n = 2)
  // reach the ceilings 0.25 and 0.01 at dt = 0.2 l0 / U.
  const config::Fluid& f = per_time.fluid();
  const double g = std::hypot(per_time.gravity().x(), per_time.gravity().y());
  const double height = f.water(0).upper().y() - f.tank().lower().y();
  const double time_unit = f.l0() / std::sqrt(2.0 * g * height);
  const double dt = 0.25 * f.divergence_relaxation_time() * time_unit;
  ASSERT_DOUBLE_EQ(std::pow(dt / time_unit / f.density_relaxation_time(), 2), f.gamma());
  // The same to rounding (relative 1e-9 of rho g h: the weights computed from the times differ
  // from 0.25 and 0.01 in their last bits).
  const double scale = f.density() * g * height;
  const std::vector<double> a = pressures_after(per_step, file, dt, 30);
  EXPECT_LT(largest_difference(a, pressures_after(per_time, file, dt, 30)), 1e-9 * scale);
  // At twice the step the ceilings hold: the very same bits.
  EXPECT_EQ(pressures_after(per_step, file, 2 * dt, 30),
            pressures_after(per_time, file, 2 * dt, 30));
  // At half the step the same times weigh 0.125 and 0.0025 a step: not the ceilings' run.
  config::Case halved = per_step;
  halved.mutable_fluid()->set_divergence_relaxation(0.125);
  halved.mutable_fluid()->set_gamma(0.0025);
  const std::vector<double> d = pressures_after(per_time, file, dt / 2, 30);
  EXPECT_LT(largest_difference(pressures_after(halved, file, dt / 2, 30), d), 1e-9 * scale);
  EXPECT_GT(largest_difference(pressures_after(per_step, file, dt / 2, 30), d), 1e-6 * scale);
}

}  // namespace
