// An elastic flap in a heaving tank (cases/tank_flap_coarse.case) through the three processes:
// fluid and structure both solved in the tank's frame, where weight and buoyancy follow the
// apparent gravity g'(t) = g - y''(t). Over the second cycle, when the start's swing has died
// out, the flap sags as the cantilever under (rho_s - rho) t g' per unit length, and the water
// holds it up by Archimedes' rho g' t L.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/support/coupled_run.hpp"
#include "tests/support/csv.hpp"

namespace {

using mpsfem::testing::Columns;
using mpsfem::testing::read_csv;

// The case's flap, water and heave.
constexpr double kRhoS = 3000.0, kRho = 1000.0, kE = 6e6, kT = 0.01, kL = 0.1, kG = 9.81;
constexpr double kHeave = 0.2, kPeriod = 2.0, kFirst = 1.5, kLast = 3.5;  // the cycle measured

double apparent_gravity(double t) {
  const double w = 2.0 * std::numbers::pi / kPeriod;
  return kG - kHeave * w * w * std::sin(w * t);
}

// Least squares v = a + b g' over the measured cycle: {mean of v, b}.
std::pair<double, double> against_gravity(const Columns& c, const std::string& column) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < c.at("t").size(); ++i) {
    const double t = c.at("t")[i];
    if (t < kFirst || t > kLast) continue;
    const double x = apparent_gravity(t), y = c.at(column)[i];
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return {sy / n, (n * sxy - sx * sy) / (n * sxx - sx * sx)};
}

TEST(TankFlap, SagsUnderWeightLessBuoyancyInTheHeavingFrame) {
  auto r = mpsfem::testing::launch(std::string(MPSFEM_SOURCE_DIR) + "/cases/tank_flap_coarse.case",
                                   "fluid_mps", "structure_fem", "tank_flap");
  ASSERT_EQ(r.coupler->wait(900), 0) << r.coupler->log();  // no fluid has left the tank
  ASSERT_EQ(r.fluid->wait(10), 0) << r.fluid->log();
  ASSERT_EQ(r.structure->wait(10), 0) << r.structure->log();
  const Columns s = read_csv(r.out + "/structure_series.csv");
  const Columns c = read_csv(r.out + "/coupler_series.csv");

  // The fluid's force and the structure's load agree within 2% on every step (to round-off,
  // measured: the flap's particles and nodes lie in step).
  double worst = 0.0;
  for (double m : c.at("mismatch")) worst = std::max(worst, m);
  RecordProperty("worst_mismatch", std::to_string(worst));
  EXPECT_LT(worst, 0.02);

  // Tip: -(rho_s - rho) t g' L^4 / (8 EI), its slope in g' times the first wet mode's dynamic
  // amplification 1 / (1 - (0.5 Hz / 3.3 Hz)^2) = 1.023. A structure that ignored the frame
  // would sag by its constant weight less a buoyancy growing with g': the slope's sign flips.
  // Measured 2026-12-22: the mean +2.2% and the slope -7.7% on two threads, +2.1% and -6.5% on one.
  // A slope over one heave cycle scatters: over four more runs, the CFL number moved by up to 2%,
  // the mean +0.1 to +3.2% and the slope -6.0 to +5.7% (+4.1% and +0.9% with Eq. 6 on 4.01 l0, the
  // default until 2026-12-20). Asserted: the mean within 8%, the slope within 15% (10% until
  // 2026-12-22, when a change of the steps alone moved it from -2.5% to -7.7%).
  const double ei = kE * kT * kT * kT / 12.0;
  const double per_gravity = -(kRhoS - kRho) * kT * std::pow(kL, 4) / (8.0 * ei);
  const auto [tip, tip_slope] = against_gravity(s, "tip_dy");
  RecordProperty("tip_over_theory", std::to_string(tip / (per_gravity * kG)));
  RecordProperty("tip_slope_over_theory", std::to_string(tip_slope / (1.023 * per_gravity)));
  EXPECT_NEAR(tip, per_gravity * kG, 0.08 * std::fabs(per_gravity * kG));
  EXPECT_NEAR(tip_slope, 1.023 * per_gravity, 0.15 * std::fabs(per_gravity));

  // The water's upward force: Archimedes, rho g' t L (the free end's push is along the flap).
  // Measured 2026-12-22: the mean -2.9%, the slope +13.4% on two threads, -2.8% and +5.0% on one;
  // over the four perturbed runs above the mean -3.1 to -4.0% and the slope -12.1 to +6.9% (-5.1%
  // and -6.8% with Eq. 6 on 4.01 l0, the default until 2026-12-20). Asserted: the mean within 10%,
  // the slope within 25% (15% until 2026-12-22, when the change of the steps moved it from
  // -0.0% to +13.4%); an Archimedes that ignored the frame's g' would be 100% off. Before the
  // wall pressure was carried out to the face (fluid_mps/solver.cpp) the flap, two particles thick,
  // was held up by half of it.
  const auto [lift, lift_slope] = against_gravity(s, "fy");
  RecordProperty("lift_over_archimedes", std::to_string(lift / (kRho * kG * kT * kL)));
  RecordProperty("lift_slope_over_archimedes", std::to_string(lift_slope / (kRho * kT * kL)));
  EXPECT_NEAR(lift, kRho * kG * kT * kL, 0.10 * kRho * kG * kT * kL);
  EXPECT_NEAR(lift_slope, kRho * kT * kL, 0.25 * kRho * kT * kL);
}

}  // namespace
