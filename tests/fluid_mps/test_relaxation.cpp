// fluid.divergence_relaxation_time and density_relaxation_time: Eq. 8's two weights per unit time,
// alpha = min(1, dt / tau) and gamma = min(1, (dt / tau_n)^2). At the step where they are 0.25 and
// 0.01 they are the per-step weights (the same pressures over 30 steps of the hydrostatic tank),
// and at other steps they follow dt and dt^2.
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

TEST(RelaxationTime, IsThePerStepRelaxationAtTheMatchingStep) {
  const std::string file = mpsfem::testing::case_path("hydrostatic_tank");
  config::Case per_step = load_case(file);
  per_step.mutable_fluid()->set_divergence_relaxation(0.25);
  per_step.mutable_fluid()->set_gamma(0.01);
  const config::Case per_time = load_case(file);  // the defaults: both per unit time
  // The times are in l0 / U, U = sqrt(2 g H) for this tank: the step at which the defaults
  // weigh 0.25 and 0.01 is 0.2 l0 / U (tau = 0.8 and tau_n = 2 times l0 / U).
  const config::Fluid& f = per_time.fluid();
  const double height = f.water(0).upper().y() - f.tank().lower().y();
  const double dt = 0.25 * f.divergence_relaxation_time() * f.l0() / std::sqrt(2.0 * 9.81 * height);
  ASSERT_DOUBLE_EQ(
      std::pow(dt / (f.l0() / std::sqrt(2.0 * 9.81 * height)) / f.density_relaxation_time(), 2),
      0.01);
  const std::vector<double> a = pressures_after(per_step, file, dt, 30);
  const std::vector<double> b = pressures_after(per_time, file, dt, 30);
  ASSERT_EQ(a.size(), b.size());
  // The same to rounding: alpha and gamma computed from the times differ from 0.25 and 0.01 in
  // their last bits only (relative 1e-9 of rho g h, an exact property within round-off).
  const double scale = f.density() * 9.81 * height;
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9 * scale) << i;
  // At half the step the same times weigh 0.125 and 0.0025 a step: not the per-step run.
  per_step.mutable_fluid()->set_divergence_relaxation(0.125);
  per_step.mutable_fluid()->set_gamma(0.0025);
  const std::vector<double> c = pressures_after(per_step, file, dt / 2, 30);
  const std::vector<double> d = pressures_after(per_time, file, dt / 2, 30);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_NEAR(c[i], d[i], 1e-9 * scale) << i;
  double largest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) largest = std::max(largest, std::abs(d[i] - a[i]));
  EXPECT_GT(largest, 1e-6 * scale);
}

}  // namespace
