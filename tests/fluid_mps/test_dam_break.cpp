// Dam breaks against experiments: Koshizuka & Oka's (1996) at l0 = 8 mm, its surge front against
// theirs and Martin & Moyce's; Lobovsky et al.'s (2014) at H / 40, the pressure on the end wall.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "common/error.hpp"
#include "fluid_mps/scene.hpp"
#include "tests/fluid_mps/run_fluid.hpp"
#include "tests/support/csv.hpp"

namespace {

using namespace mpsfem;

// The coarse case's surge front to T = 3 as (T, Z), T = t sqrt(2 g / L), Z = x / L, with an
// option of the fluid set.
std::vector<std::pair<double, double>> surge_front(
    const std::function<void(config::Fluid&)>& option = [](config::Fluid&) {}) {
  const std::string file = mpsfem::testing::case_path("dam_break_coarse");
  config::Case cfg = load_case(file);
  option(*cfg.mutable_fluid());
  const double L = cfg.fluid().water(0).upper().x(), g = 9.81;
  const double scale = std::sqrt(2.0 * g / L);
  cfg.set_end_time(3.0 / scale);
  mps::Solver solver(cfg, mps::build_scene(cfg, file));
  std::vector<std::pair<double, double>> front{{0.0, solver.front_x() / L}};
  mpsfem::testing::run_fluid(cfg, solver, [&](const mps::Solver& s) {
    front.emplace_back(s.time() * scale, s.front_x() / L);
  });
  return front;
}

// Relative RMS error of Z over the experiment's points with T < 3, the run read at T - shift
// (interpolated): a positive shift is a later start of the experiment than of the run.
double relative_rms(const std::vector<std::pair<double, double>>& front,
                    const std::vector<std::pair<double, double>>& data, double shift) {
  double sum = 0.0;
  int count = 0;
  for (const auto& [T, Z] : data) {
    const double t = T - shift;
    if (T >= 3.0 || t < 0.0 || t > front.back().first) continue;
    sum += std::pow((mpsfem::testing::interpolate(front, t) - Z) / Z, 2);
    ++count;
  }
  return std::sqrt(sum / count);
}

TEST(DamBreak, SurgeFrontFollowsTheExperiment) {
  const auto data = mpsfem::testing::reference_points("dam_break_koshizuka_oka_1996.csv");
  ASSERT_GE(data.size(), 8u) << "reference data not found beside the repository";
  const double rms = relative_rms(surge_front(), data, 0.0);
  RecordProperty("relative_rms", std::to_string(rms));
  // A regression ceiling, not a check against the experiment: 9.82% measured on one and on two
  // threads (2026-12-22; 9.84% before that day's change of the steps; 9.13% with Eq. 6 on 4.01
  // l0, the default until 2026-12-20; 9.03% with that and Eq. 4's gradient).
  // Koshizuka & Oka's front falls behind the run's more and more (0.03 of T at T = 0.8, 0.36 at T
  // = 2.7) where Martin & Moyce's keeps one lead (next test; docs/validation.md), so a raw RMS
  // mixes the experiments' start with their speed; 10% catches a solver that got worse.
  EXPECT_LT(rms, 0.10);
}

// Martin & Moyce's larger column (a = 2.25 in) runs at the run's speed once their later start
// is taken out: the best shift of their time axis leaves an RMS under the 3% issue 16 asks,
// a check against the experiment with 0.9 point of margin over the 2.03% measured on one and
// on two threads (2026-12-22, best shift +0.190; 2.00-2.07% with the CFL number moved by up to
// 2%; 1.07-1.12% at 4 and 2 mm, docs/validation.md; with Eq. 6 on 4.01 l0, the default until
// 2026-12-20, 1.66% at +0.186). The shift is a
// start delay of the experiment, so it must be positive, and below 0.4 (20 ms at that scale).
void expect_martin_and_moyce_after_their_start(
    const std::vector<std::pair<double, double>>& front) {
  const auto data = mpsfem::testing::reference_points("dam_break_martin_moyce_1952.csv", "2.25");
  ASSERT_GE(data.size(), 4u) << "reference data not found beside the repository";
  double best = 0.0, best_rms = relative_rms(front, data, 0.0);
  for (int k = -500; k <= 500; ++k) {
    const double rms = relative_rms(front, data, k / 1000.0);
    if (rms < best_rms) best = k / 1000.0, best_rms = rms;
  }
  ::testing::Test::RecordProperty("shift", std::to_string(best));
  ::testing::Test::RecordProperty("shifted_rms", std::to_string(best_rms));
  EXPECT_GT(best, 0.0);
  EXPECT_LT(best, 0.4);
  EXPECT_LT(best_rms, 0.03);
}

TEST(DamBreak, SurgeFrontKeepsMartinAndMoyceSpeedAfterTheirStart) {
  expect_martin_and_moyce_after_their_start(surge_front());
}

// The same with every particle shifted by the fastest particle's speed (fluid.shifting_speed
// FASTEST, Xu et al. 2009's scale, the default until 2026-12-19): the same check against the
// experiment, 2.04% measured after a shift of +0.190 on one and on two threads (1.64% with
// Eq. 6 on 4.01 l0).
TEST(DamBreak, SurgeFrontWithShiftingByTheFastestSpeedKeepsMartinAndMoyceSpeed) {
  expect_martin_and_moyce_after_their_start(
      surge_front([](config::Fluid& f) { f.set_shifting_speed(config::Fluid::FASTEST); }));
}

// The late front speed against both of Martin & Moyce's columns over one window, that of the
// larger column's points in 1.5 <= T <= 3.1 (T = 1.997-2.547; the smaller column read linearly
// between its points there): 1.278 and 1.362, 6.6% apart, the experiment's own spread and more
// than the 2% issue 16 asks of a single column. A check against the experiment with the
// spread as its tolerance: the run's speed lies between the columns' (measured 1.333 on one and
// on two threads, +1.0% of their mean, 2026-12-22). Over a window this short the speed of one
// run scatters: with the CFL number moved by up to 2% it is 1.321-1.333 here, and 1.295-1.367
// and 1.321-1.372 at 4 and 2 mm (means +1.4% and +1.5%; without particle shifting 1.329-1.351,
// 1.345-1.398 and 1.302-1.387; docs/validation.md, "The late front speed over seven runs"). It
// checks the coarse case only.
TEST(DamBreak, LateFrontSpeedLiesBetweenMartinAndMoyceColumns) {
  const auto small = mpsfem::testing::reference_points("dam_break_martin_moyce_1952.csv", "1.125");
  const auto large = mpsfem::testing::reference_points("dam_break_martin_moyce_1952.csv", "2.25");
  ASSERT_GE(large.size(), 4u) << "reference data not found beside the repository";
  std::vector<double> window;
  for (const auto& [T, Z] : large)
    if (T >= 1.5 && T <= 3.1) window.push_back(T);
  ASSERT_GE(window.size(), 2u);
  const double a = window.front(), b = window.back();
  auto speed = [&](const std::vector<std::pair<double, double>>& s) {
    return (mpsfem::testing::interpolate(s, b) - mpsfem::testing::interpolate(s, a)) / (b - a);
  };
  const double run = speed(surge_front()), lo = speed(large), hi = speed(small);
  RecordProperty("late_speed", std::to_string(run));
  EXPECT_GT(run, lo);
  EXPECT_LT(run, hi);
}

// Lobovsky et al.'s dam break at H / 40: the pressure on the end wall at their sensors P1, P3 and
// P4 (3, 30 and 80 mm above the floor) against their measurement, in T = t sqrt(g/H) and P = p /
// (rho g H). Checks against the experiment: the front strikes the wall within 0.25 of T of their
// impact at P1 (T = 2.43; measured +0.11 here on one and on two threads, 2026-12-22); while the
// water piles up against the wall (3.5 <= T < 5.5) the load on the wall's lowest 80 mm, the
// trapezoidal integral of the three sensors' means, is within 10% of theirs (measured -5.2% on
// two threads, -5.7% on one; -8.1% with Eq. 6's Laplacian on 4.01 l0, the default until
// 2026-12-20). P1's and P3's means lie within 30% of theirs (+13.9% and +1.5%; on one thread +14.3%
// and +0.8%). P4, ten particles up the wall, is the sensor the resolution limits (nearer at H / 80,
// docs/validation.md): within 35% (-28.5%, -29.2% on one thread; -26.8 to -30.4% with the CFL
// number moved by up to 1%, the scatter of any change to the steps). A regression ceiling: P1's
// step-to-step noise there stays below 0.05 (0.019 measured on either).
TEST(DamBreak, WallPressureFollowsLobovsky) {
  const char* sensors[] = {"P1", "P3", "P4"};
  const std::string file = mpsfem::testing::case_path("dam_break_lobovsky_coarse");
  config::Case cfg = load_case(file);
  const double H = cfg.fluid().water(0).upper().y(), g = 9.81, rho = cfg.fluid().density();
  const double scale = std::sqrt(g / H);
  std::vector<std::vector<std::pair<double, double>>> data, run(3);
  std::vector<double> height;
  for (int k = 0; k < 3; ++k) {
    data.push_back(
        mpsfem::testing::reference_points("dam_break_lobovsky_2014_pressure.csv", sensors[k]));
    ASSERT_GE(data[k].size(), 40u) << "reference data not found beside the repository";
    ASSERT_EQ(cfg.fluid().probes(k).name(), std::string("lobovsky_") + sensors[k]);
    height.push_back(cfg.fluid().probes(k).point().y());
  }
  cfg.set_end_time(5.5 / scale);
  mps::Solver solver(cfg, mps::build_scene(cfg, file));
  mpsfem::testing::run_fluid(cfg, solver, [&](const mps::Solver& s) {
    for (int k = 0; k < 3; ++k) {
      const config::Vector& x = cfg.fluid().probes(k).point();
      run[k].emplace_back(s.time() * scale, s.probe_pressure(x.x(), x.y()) / (rho * g * H));
    }
  });
  const auto arrival = [](const std::vector<std::pair<double, double>>& series) {
    for (const auto& [T, P] : series)
      if (T >= 2.0 && P > 0.1) return T;  // no front reaches the wall before T = 2
    return 1e9;
  };
  const auto mean = [](const std::vector<std::pair<double, double>>& series) {
    double sum = 0.0;
    int n = 0;
    for (const auto& [T, P] : series)
      if (T >= 3.5 && T < 5.5) sum += P, ++n;
    return sum / n;
  };
  const auto wall_load = [&](auto&& mean_of) {
    double load = 0.0;
    for (int k = 1; k < 3; ++k)
      load += 0.5 * (mean_of(k - 1) + mean_of(k)) * (height[k] - height[k - 1]);
    return load;
  };
  const double load = wall_load([&](int k) { return mean(run[k]); }),
               load_data = wall_load([&](int k) { return mean(data[k]); });
  double flip = 0.0;
  int steps = 0;
  for (std::size_t k = 1; k < run[0].size(); ++k)
    if (run[0][k - 1].first >= 3.5)
      flip += std::pow((run[0][k].second - run[0][k - 1].second) / 2, 2), ++steps;
  flip = std::sqrt(flip / steps);
  RecordProperty("arrival", std::to_string(arrival(run[0])));
  RecordProperty("wall_load_over_experiment", std::to_string(load / load_data));
  RecordProperty("flip", std::to_string(flip));
  EXPECT_NEAR(arrival(run[0]), arrival(data[0]), 0.25);
  EXPECT_NEAR(load / load_data, 1.0, 0.10);
  for (int k = 0; k < 3; ++k) {
    RecordProperty(std::string("mean_") + sensors[k], std::to_string(mean(run[k])));
    EXPECT_NEAR(mean(run[k]) / mean(data[k]), 1.0, k < 2 ? 0.30 : 0.35) << sensors[k];
  }
  EXPECT_LT(flip, 0.05);
}

// Bit for bit on several threads (ctest runs this at two): the thread split of every particle
// loop and of the PPE's reductions is fixed, so a rerun repeats the violent run (0.2 s: the
// surge three quarters of the way to the far wall).
TEST(DamBreak, SameThreadCountGivesIdenticalResults) {
  ASSERT_GE(omp_get_max_threads(), 2) << "run at two threads or more (ctest sets OMP_NUM_THREADS)";
  const std::string file = mpsfem::testing::case_path("dam_break_coarse");
  config::Case cfg = load_case(file);
  cfg.set_end_time(0.2);
  mps::Solver a(cfg, mps::build_scene(cfg, file)), b(cfg, mps::build_scene(cfg, file));
  mpsfem::testing::run_fluid(cfg, a, [](const mps::Solver&) {});
  mpsfem::testing::run_fluid(cfg, b, [](const mps::Solver&) {});
  ASSERT_EQ(a.steps(), b.steps());
  for (int d = 0; d < mps::kDim; ++d) {
    EXPECT_EQ(a.particles().r[d], b.particles().r[d]);
    EXPECT_EQ(a.particles().u[d], b.particles().u[d]);
  }
  EXPECT_EQ(a.particles().p, b.particles().p);
}

TEST(DamBreak, FixedStepAboveTheCflLimitIsRefused) {
  const std::string file = mpsfem::testing::case_path("dam_break_coarse");
  config::Case cfg = load_case(file);
  cfg.mutable_fluid()->set_fixed_dt(0.01);
  mps::Solver s(cfg, mps::build_scene(cfg, file));
  try {
    s.stable_dt();
    FAIL() << "expected an error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("fluid.fixed_dt = 0.01 exceeds the CFL limit"),
              std::string::npos)
        << e.what();
  }
}

TEST(DamBreak, RunawayParticleStopsTheRunNamingIt) {
  const std::string file = mpsfem::testing::case_path("dam_break_coarse");
  config::Case cfg = load_case(file);
  cfg.mutable_fluid()->set_max_velocity(0.5);  // the surge exceeds this within 0.1 s
  mps::Solver s(cfg, mps::build_scene(cfg, file));
  try {
    mpsfem::testing::run_fluid(cfg, s, [](const mps::Solver&) {});
    FAIL() << "expected an error";
  } catch (const UserError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fluid particle"), std::string::npos) << what;
    EXPECT_NE(what.find("above the runaway limit 0.500000 m/s"), std::string::npos) << what;
  }
}

}  // namespace

namespace {

// An outflow takes out the water that passes it and nothing else: each particle is either still
// in the scene (and at most reorder_every steps of travel, one l0 each at most, past the
// outflow) or gone, and none comes back.
TEST(DamBreak, OutflowRemovesOnlyWaterPastIt) {
  const std::string file = mpsfem::testing::case_path("dam_break_coarse");
  config::Case cfg = load_case(file);
  const double x_out = 0.4;  // 2.7 L from the left wall: the front passes it at T = 2.3
  cfg.mutable_fluid()->set_outflow_x(x_out);
  cfg.set_end_time(3.0 / std::sqrt(2.0 * 9.81 / cfg.fluid().water(0).upper().x()));  // T = 3
  mps::Solver s(cfg, mps::build_scene(cfg, file));
  const std::size_t initial = s.particles().size();
  std::size_t last = initial;
  double beyond = 0.0;
  mpsfem::testing::run_fluid(cfg, s, [&](const mps::Solver& solver) {
    const auto& ps = solver.particles();
    EXPECT_LE(ps.size(), last);
    last = ps.size();
    for (std::size_t i = ps.first_fluid; i < ps.size(); ++i)
      beyond = std::max(beyond, ps.r[0][i] - x_out);
  });
  EXPECT_LT(last, initial);  // the surge reached the outflow
  EXPECT_LE(beyond, cfg.fluid().reorder_every() * cfg.fluid().l0());
}

}  // namespace
