// The fluid in a moving tank, solved in the tank's frame: the still tank heaved (the pressure
// follows the apparent gravity) and rolled to a tilt (the tilted hydrostatic pressure), and the
// swayed tank's free sloshing against linear theory, and its forced sloshing against Faltinsen et
// al.'s experiment.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tests/fluid_mps/run_fluid.hpp"
#include "tests/support/csv.hpp"

namespace {

using namespace mpsfem;

TEST(Sloshing, HeavedTankPressureFollowsTheApparentGravity) {
  const std::string file = mpsfem::testing::case_path("hydrostatic_tank");
  config::Case cfg = load_case(file);
  auto* heave = cfg.mutable_tank_motion()->mutable_heave();
  heave->set_amplitude(0.005);  // 0.79 m/s^2 at its peak, 8% of g, every 0.5 s
  heave->set_period(0.5);
  mps::Solver solver(cfg, mps::build_scene(cfg, file));
  const TankMotion tank(cfg);
  const auto& probe = cfg.fluid().probes(0).point();
  const double rho = cfg.fluid().density(), h = cfg.fluid().water(0).upper().y() - probe.y();
  // p against rho g' h with g' = -f_y the apparent gravity, over the second half second, by
  // least squares: p = a + b g'.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  mpsfem::testing::run_fluid(cfg, solver, [&](const mps::Solver& s) {
    if (s.time() < 0.5) return;
    const double g = -tank.frame(s.time()).uniform[1], p = s.probe_pressure(probe.x(), probe.y());
    sx += g;
    sy += p;
    sxx += g * g;
    sxy += g * p;
    ++n;
  });
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double mean_ratio = sy / (rho * h * sx);
  // Against rho g' h: the slope rho h within 5%, the mean of p over that of rho g' h 1 within 5%
  // (measured 2026-12-22: slope 0.989 and mean 1.0119 on two threads, 0.996 and 1.0123 on one;
  // 0.986 and 1.0133 before that day's change of the steps; 1.016 and 1.0066 with Eq. 6 on 4.01 l0,
  // the default until 2026-12-20; the still tank's probe reads 1.0123, test_hydrostatic).
  RecordProperty("slope_over_rho_h", std::to_string(slope / (rho * h)));
  RecordProperty("mean_over_rho_g_h", std::to_string(mean_ratio));
  EXPECT_NEAR(slope / (rho * h), 1.0, 0.05);
  EXPECT_NEAR(mean_ratio, 1.0, 0.05);
}

// The still tank rolled by 10 degrees over 2 s (a quarter cycle of an 8 s roll, which ends at
// rest) and held: the water settles level in the world, and the pressure at a point x of the
// tank is rho g ((L/2 - x) sin theta + (h - y) cos theta), the depth below a surface through
// the middle of the tank at the still level (the area is kept).
TEST(Sloshing, RolledTankSettlesToTheTiltedHydrostaticPressure) {
  const std::string file = mpsfem::testing::case_path("hydrostatic_tank");
  config::Case cfg = load_case(file);
  cfg.set_end_time(4.0);
  auto* fluid = cfg.mutable_fluid();
  auto* roll = cfg.mutable_tank_motion()->mutable_roll();
  roll->set_amplitude(10.0);
  roll->set_period(8.0);
  roll->set_cycles(0.25);
  cfg.mutable_tank_motion()->mutable_roll_center()->set_x(0.2);
  for (const double x : {0.05, 0.35}) {
    auto* probe = fluid->add_probes();
    probe->set_name("p");
    probe->mutable_point()->set_x(x);
    probe->mutable_point()->set_y(0.05);
  }
  mps::Solver solver(cfg, mps::build_scene(cfg, file));
  const double rho = fluid->density(), g = 9.81, theta = 10.0 * std::numbers::pi / 180.0;
  const double width = fluid->tank().upper().x(), level = fluid->water(0).upper().y();
  double sum[2] = {0.0, 0.0};
  int n = 0;
  mpsfem::testing::run_fluid(cfg, solver, [&](const mps::Solver& s) {
    if (s.time() < 2.5) return;  // the roll ends at 2 s
    for (int k = 0; k < 2; ++k) {
      const auto& p = cfg.fluid().probes(k + 1).point();
      sum[k] += s.probe_pressure(p.x(), p.y());
    }
    ++n;
  });
  for (int k = 0; k < 2; ++k) {
    const auto& p = cfg.fluid().probes(k + 1).point();
    const double expected =
        rho * g * ((0.5 * width - p.x()) * std::sin(theta) + (level - p.y()) * std::cos(theta));
    RecordProperty(k == 0 ? "deep_side_error" : "shallow_side_error",
                   std::to_string(sum[k] / n / expected - 1.0));
    // Within 2% (measured 2026-12-22 over 2.5-4 s: +1.05% and +1.25% on two threads, +1.25% and
    // +1.61% on one; +1.19% and +1.19% before that day's change of the steps; +0.83% and +1.03%
    // with Eq. 6 on 4.01 l0, the default until 2026-12-20; the still tank's centre probe reads
    // +1.23%).
    EXPECT_NEAR(sum[k] / n, expected, 0.02 * expected) << "probe at x = " << p.x();
  }
}

TEST(Sloshing, FreeSloshingKeepsLinearTheorysPeriod) {
  const std::string file = mpsfem::testing::case_path("sloshing_sway_coarse");
  const config::Case cfg = load_case(file);
  mps::Solver solver(cfg, mps::build_scene(cfg, file));
  const double width = cfg.fluid().tank().upper().x() - cfg.fluid().tank().lower().x();
  const double depth = cfg.fluid().water(0).upper().y(), g = 9.81;
  const double k = std::numbers::pi / width;  // the first mode: half a wave across the tank
  const double period = 2.0 * std::numbers::pi / std::sqrt(g * k * std::tanh(k * depth));
  const double end_of_sway = cfg.tank_motion().sway().cycles() * cfg.tank_motion().sway().period();
  const double left = cfg.fluid().gauges(0).x(), right = cfg.fluid().gauges(1).x();
  std::vector<std::pair<double, double>> s;  // the antisymmetric surface elevation at the walls
  mpsfem::testing::run_fluid(cfg, solver, [&](const mps::Solver& f) {
    if (f.time() < end_of_sway) return;
    s.emplace_back(f.time(), 0.5 * (f.level(left) - f.level(right)));
  });
  // Averaged over 0.05 s, and about its mean.
  const auto averaged = mpsfem::testing::moving_average(s, 0.025);
  std::vector<double> t(s.size()), smooth(s.size());
  double mean = 0.0;
  for (const auto& [time, v] : s) mean += v / s.size();
  for (std::size_t i = 0; i < s.size(); ++i) {
    t[i] = s[i].first;
    smooth[i] = averaged[i].second - mean;
  }
  std::vector<double> crossings;
  for (std::size_t i = 0; i + 1 < smooth.size(); ++i)
    if ((smooth[i] < 0.0) != (smooth[i + 1] < 0.0))
      crossings.push_back(t[i] - smooth[i] * (t[i + 1] - t[i]) / (smooth[i + 1] - smooth[i]));
  ASSERT_GE(crossings.size(), 3u) << "no free sloshing after the sway";
  const double measured = 2.0 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
  // Against linear theory (0.7475 s) within 3% (measured 2026-12-22: +0.68% on two
  // threads, +0.14% on one; +0.89% before that day's change of the steps, -0.37% without particle
  // shifting, -1.81% recorded at the build of 2026-12-20; +0.24% with Eq. 6 on 4.01 l0, the default
  // until 2026-12-20; Eq. 4's pair sum instead sloshes 7-14% too fast).
  RecordProperty("period_error", std::to_string(measured / period - 1.0));
  EXPECT_NEAR(measured, period, 0.03 * period);
}

// Faltinsen et al.'s (2000) swayed tank at l0 = 20 mm over its first two sway periods, against
// their measured elevation 0.05 m from the left wall. Checks against the experiment: the RMS
// difference over t <= 2.6 s stays within 0.3 of their largest elevation there (0.142 m;
// measured 0.19 of it on one and on two threads (0.186 / 0.192), 2026-12-22, 0.16 before that day's
// changes, 0.20 with Eq. 6 on 4.01 l0, the default until 2026-12-20), and in each of their
// half-cycles (between sign changes) the run's extreme of the same sign is within 0.035 m, a
// quarter of that crest, of theirs (worst measured 0.019 m on either, 0.017 before, 0.022 with Eq.
// 6: the run's crests and troughs overshoot theirs and come 0.04-0.2 s early; at l0 = 10 mm
// docs/validation.md).
TEST(Sloshing, SwayedTankFollowsFaltinsensExperiment) {
  const auto data = mpsfem::testing::reference_points("sloshing_faltinsen_2000.csv");
  ASSERT_GE(data.size(), 100u) << "reference data not found beside the repository";
  const std::string file = mpsfem::testing::case_path("sloshing_faltinsen_coarse");
  config::Case cfg = load_case(file);
  const double end = 2.6, depth = cfg.fluid().water(0).upper().y();
  cfg.set_end_time(end + 0.1);
  ASSERT_EQ(cfg.fluid().gauges(0).name(), "faltinsen");
  const double x = cfg.fluid().gauges(0).x();
  mps::Solver solver(cfg, mps::build_scene(cfg, file));
  std::vector<std::pair<double, double>> run;
  mpsfem::testing::run_fluid(
      cfg, solver, [&](const mps::Solver& f) { run.emplace_back(f.time(), f.level(x) - depth); });
  run = mpsfem::testing::moving_average(run, 0.025);  // over 0.05 s
  double sum = 0.0, largest = 0.0;
  int n = 0;
  for (const auto& [t, e] : data) {
    if (t > end) continue;
    sum += std::pow(mpsfem::testing::interpolate(run, t) - e, 2);
    largest = std::max(largest, std::fabs(e));
    ++n;
  }
  const double rms = std::sqrt(sum / n);
  RecordProperty("rms_over_largest", std::to_string(rms / largest));
  EXPECT_LT(rms, 0.3 * largest);
  // The experiment's half-cycles (runs of one sign, over 0.1 s long: the digitising flickers).
  std::size_t first = 0;
  double worst = 0.0;
  for (std::size_t k = 1; k <= data.size(); ++k) {
    if (k < data.size() && (data[k].second < 0.0) == (data[first].second < 0.0)) continue;
    const double lo = data[first].first, hi = data[k - 1].first,
                 sign = data[first].second < 0 ? -1 : 1;
    if (hi > end) break;
    if (hi - lo >= 0.1) {
      double theirs = 0.0, ours = 0.0;
      for (std::size_t j = first; j < k; ++j) theirs = std::max(theirs, sign * data[j].second);
      for (const auto& [t, e] : run)
        if (t >= lo && t <= hi) ours = std::max(ours, sign * e);
      EXPECT_NEAR(ours, theirs, 0.035) << "half-cycle " << lo << "-" << hi << " s";
      worst = std::max(worst, std::fabs(ours - theirs));
    }
    first = k;
  }
  RecordProperty("worst_extreme_difference", std::to_string(worst));
}

}  // namespace
