// Water entry of the paper's cylinder through the three processes, at the coarse resolution of
// the test suite (l0 = 8 mm): fluid_mps with structure_rigid, and with structure_fem.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "tests/support/coupled_run.hpp"
#include "tests/support/csv.hpp"

namespace {

using mpsfem::testing::Columns;
using mpsfem::testing::read_csv;

const std::string kCases = std::string(MPSFEM_SOURCE_DIR) + "/cases/";
constexpr double kRho = 1000.0, kR = 0.055, kV0 = 2.955;

struct Result {
  Columns structure, coupler, fluid;
  mpsfem::testing::CoupledRun run;  // its output is removed at the end of a passing test
};

Result run(const std::string& name, const std::string& structure) {
  auto r = mpsfem::testing::launch(kCases + name + ".case", "fluid_mps", structure, name);
  EXPECT_EQ(r.coupler->wait(300), 0) << r.coupler->log();
  EXPECT_EQ(r.fluid->wait(10), 0) << r.fluid->log();
  EXPECT_EQ(r.structure->wait(10), 0) << r.structure->log();
  Columns s = read_csv(r.out + "/structure_series.csv"),
          c = read_csv(r.out + "/coupler_series.csv"), f = read_csv(r.out + "/fluid_series.csv");
  return {std::move(s), std::move(c), std::move(f), std::move(r)};
}

// y(t) at `when`, linear between the samples of a time series (clamped at its ends).
double at_time(const std::vector<double>& t, const std::vector<double>& y, double when) {
  const auto k = std::lower_bound(t.begin(), t.end(), when) - t.begin();
  if (k == 0) return y.front();
  if (k == static_cast<std::ptrdiff_t>(t.size())) return y.back();
  const double w = (when - t[k - 1]) / (t[k] - t[k - 1]);
  return (1.0 - w) * y[k - 1] + w * y[k];
}

// Momentum theory: (m + m_a(s)) V = m V0 + the impulse of weight and buoyancy, with the added mass
// of a half-width c, m_a = rho pi c^2 / 2, c^2 = 4 R s (Wagner, an upper bound of the wetted
// width) or 2 R s - s^2 (von Karman, a lower one).
double added_mass(double s, bool wagner) {
  const double c2 = wagner ? 4.0 * kR * s : 2.0 * kR * s - s * s;
  return kRho * std::numbers::pi / 2.0 * c2;
}

// Area of the circle below the still water level at penetration s.
double submerged_area(double s) {
  s = std::clamp(s, 0.0, 2.0 * kR);
  return kR * kR * std::acos((kR - s) / kR) - (kR - s) * std::sqrt(2.0 * kR * s - s * s);
}

void expect_between_momentum_bounds(const Columns& s, double mass) {
  const auto& t = s.at("t");
  const auto& pen = s.at("penetration");
  const auto& vy = s.at("vy");
  constexpr double kG = 9.81;
  double momentum = mass * kV0;  // downward
  int checked = 0;
  for (std::size_t i = 0; i < pen.size(); ++i) {
    if (i > 0)
      momentum +=
          (t[i] - t[i - 1]) *
          (mass * kG - kRho * kG * 0.5 * (submerged_area(pen[i]) + submerged_area(pen[i - 1])));
    const double depth = pen[i] / (2 * kR);
    if (depth < 0.25 || depth > 0.5) continue;
    ++checked;
    EXPECT_GT(-vy[i], momentum / (mass + added_mass(pen[i], true))) << "s/D = " << depth;
    EXPECT_LT(-vy[i], momentum / (mass + added_mass(pen[i], false))) << "s/D = " << depth;
  }
  EXPECT_GT(checked, 5);
}

void expect_forces_balance(const Columns& c) {
  double worst = 0.0;
  for (std::size_t i = 0; i < c.at("mismatch").size(); ++i)
    if (std::fabs(c.at("fy_fluid")[i]) > 10.0) worst = std::max(worst, c.at("mismatch")[i]);
  EXPECT_LT(worst, 0.01);  // KFBI (Eq. 26) loses under 1% of the fluid's force
}

// Pressure noise: past the slam (0.2 < s/D < 0.7) the fluid's own force on the body (before the
// coupler's relaxation) changes from step to step by less than a quarter of its mean, and no
// step is unloaded (8 mm: 10% and none measured; with divergence_relaxation = 0.5 the change is
// 48% of the mean, the over-corrected projection flipping the pressure next to the body).
void expect_steady_load(const Result& r) {
  const auto& t = r.fluid.at("t");
  const auto& f = r.fluid.at("fy_cylinder");
  double sum = 0.0, change = 0.0;
  int count = 0, unloaded = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double depth =
        at_time(r.structure.at("t"), r.structure.at("penetration"), t[i]) / (2 * kR);
    if (depth < 0.2 || depth > 0.7) continue;
    sum += f[i];
    change += std::fabs(f[i] - f[i - 1]);
    unloaded += f[i] <= 0.0;
    ++count;
  }
  ASSERT_GT(count, 20);
  EXPECT_LT(change, 0.25 * sum) << "mean step-to-step change " << change / count << " N/m, mean "
                                << sum / count << " N/m";
  EXPECT_EQ(unloaded, 0);
}

TEST(WaterEntryRigid, HalfBuoyantCylinderSlowsAsMomentumTheoryBrackets) {
  const Result r = run("water_entry_rigid_half_buoyant_coarse", "structure_rigid");
  expect_between_momentum_bounds(r.structure, 4.752);
  expect_forces_balance(r.coupler);
  expect_steady_load(r);
  // The slam is resolved in time: several coupling steps above half the peak force, which at 8 mm
  // reaches von Karman's pi (3.14 measured; between pi and 2 pi at 2 mm, docs/validation.md).
  const auto& cd = r.structure.at("cd");
  const double peak = *std::max_element(cd.begin(), cd.end());
  EXPECT_GT(peak, 0.9 * std::numbers::pi);
  EXPECT_GE(std::count_if(cd.begin(), cd.end(), [&](double c) { return c > 0.5 * peak; }), 3);
}

TEST(WaterEntryRigid, NeutralBuoyantCylinderPenetratesDeeper) {
  const Result r = run("water_entry_rigid_neutral_buoyant_coarse", "structure_rigid");
  expect_between_momentum_bounds(r.structure, 9.503);
  const Result half = run("water_entry_rigid_half_buoyant_coarse", "structure_rigid");
  EXPECT_GT(r.structure.at("penetration").back(), half.structure.at("penetration").back());
}

// At constant speed the water's momentum is the added mass's, m_a(s) V: the impulse of the load
// up to s/D = 0.1 lies between von Karman's and 1.25 times Wagner's (measured: 0.79 Wagner, 0.99
// with divergence_relaxation = 0.5; the paper's unrelaxed source gives 1.27 and fails). Past the
// slam the drag never vanishes: every step carries a load (the unrelaxed source leaves 6 of them
// without).
TEST(WaterEntryRigid, ForcedEntryImpulseIsTheAddedMassMomentum) {
  const Result r = run("water_entry_rigid_constant_velocity_coarse", "structure_rigid");
  const auto& t = r.structure.at("t");
  const auto& fy = r.structure.at("fy");
  const auto& pen = r.structure.at("penetration");
  double impulse = 0.0;
  int unloaded = 0, after = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_DOUBLE_EQ(r.structure.at("vy")[i], -kV0);
    const double depth = pen[i] / (2 * kR);
    if (depth <= 0.1) impulse += fy[i] * (t[i] - t[i - 1]);
    if (depth >= 0.2 && depth <= 0.5) {
      ++after;
      unloaded += fy[i] <= 0.0;
    }
  }
  const double s = 0.1 * 2 * kR;
  EXPECT_GT(impulse, added_mass(s, false) * kV0);
  EXPECT_LT(impulse, 1.25 * added_mass(s, true) * kV0);
  EXPECT_GT(after, 10);
  EXPECT_EQ(unloaded, 0);
}

TEST(WaterEntryElastic, ShellCompressesVerticallyAndWidensHorizontally) {
  const Result r = run("water_entry_elastic_e1_frame_coarse", "structure_fem");
  expect_forces_balance(r.coupler);
  const auto& dv = r.structure.at("d_vertical");
  const auto i = std::min_element(dv.begin(), dv.end()) - dv.begin();
  EXPECT_LT(dv[i], 0.0);
  EXPECT_GT(r.structure.at("d_horizontal")[i], 0.0);
  EXPECT_GT(r.structure.at("penetration").back(), 0.02);
  // The structure subcycles below its own limit (Eqs. 21-22) inside the fluid's step.
  EXPECT_GT(r.coupler.at("subcycles").front(), 1.0);
}

// The rigid limit: a steel shell (E = 200 GPa) of the rigid cylinder's mass, through
// structure_fem, penetrates like structure_rigid's cylinder to 2% from 20 ms on (at most 0.5%,
// 0.5 mm, measured), and stays round (0.1 mm, against 12 mm at E = 1 GPa).
TEST(WaterEntryElastic, SteelShellEntersLikeTheRigidCylinder) {
  const Result shell = run("water_entry_elastic_e200_frame_coarse", "structure_fem");
  const Result rigid = run("water_entry_rigid_half_buoyant_coarse", "structure_rigid");
  const auto& ts = shell.structure.at("t");
  const auto& ps = shell.structure.at("penetration");
  int checked = 0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (ts[i] < 0.02) continue;
    const double rigid_depth =
        at_time(rigid.structure.at("t"), rigid.structure.at("penetration"), ts[i]);
    EXPECT_NEAR(ps[i], rigid_depth, 0.02 * rigid_depth) << "t = " << ts[i];
    ++checked;
  }
  EXPECT_GT(checked, 100);
  const auto& dv = shell.structure.at("d_vertical");
  EXPECT_LT(-*std::min_element(dv.begin(), dv.end()), 0.0005);
}

}  // namespace
