// Still water 0.3 m deep at l0 = 10 mm, 1 s: the pressure is hydrostatic and steady, and the
// water stays put.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "tests/fluid_mps/run_fluid.hpp"

namespace {

using namespace mpsfem;

// How far the water's top strays from flat, in l0: over columns 4 l0 wide, the spread of each
// column's second-highest fluid particle (one stray particle aside).
double surface_range(const mps::Solver& s, double l0) {
  const mps::Particles& ps = s.particles();
  std::map<int, std::pair<double, double>> top;  // the highest two of each column
  for (std::size_t i = ps.first_fluid; i < ps.size(); ++i) {
    auto& [first, second] =
        top.try_emplace(static_cast<int>(ps.r[0][i] / (4 * l0)), -1e300, -1e300).first->second;
    const double y = ps.r[1][i];
    if (y > first)
      second = first, first = y;
    else if (y > second)
      second = y;
  }
  double lo = 1e300, hi = -1e300;
  for (const auto& [c, t] : top) lo = std::min(lo, t.second), hi = std::max(hi, t.second);
  return (hi - lo) / l0;
}

// Over the second half second of a run of cfg: the bottom probe's mean over rho g h - 1 and its
// flip (half the change between successive steps, RMS) over rho g h; the surface's range, its
// mean over the steps and its largest.
struct ProbeRecord {
  double error, flip, surface_mean, surface_max;
};
ProbeRecord run_and_probe(const config::Case& cfg, mps::Solver& solver) {
  const auto& probe = cfg.fluid().probes(0).point();
  const double expected =
      cfg.fluid().density() * 9.81 * (cfg.fluid().water(0).upper().y() - probe.y());
  double p_sum = 0.0, flip_sum = 0.0, last = 0.0, range_sum = 0.0, range_max = 0.0;
  int p_count = 0;
  mpsfem::testing::run_fluid(cfg, solver, [&](const mps::Solver& s) {
    if (s.time() < 0.5) return;
    const double p = s.probe_pressure(probe.x(), probe.y());
    if (p_count > 0) flip_sum += 0.25 * (p - last) * (p - last);
    last = p;
    p_sum += p;
    const double range = surface_range(s, cfg.fluid().l0());
    range_sum += range;
    range_max = std::max(range_max, range);
    ++p_count;
  });
  return {p_sum / p_count / expected - 1.0, std::sqrt(flip_sum / (p_count - 1)) / expected,
          range_sum / p_count, range_max};
}

TEST(Hydrostatic, PressureIsRhoGhAndTheSurfaceStaysFlat) {
  const config::Case cfg = load_case(mpsfem::testing::case_path("hydrostatic_tank"));
  const std::string file = mpsfem::testing::case_path("hydrostatic_tank");
  mps::Solver solver(cfg, mps::build_scene(cfg, file));
  const double l0 = cfg.fluid().l0();
  const ProbeRecord record = run_and_probe(cfg, solver);
  // Against theory, rho g h, within 5% (measured 2026-12-22: +1.23% on two threads, +1.21% on one;
  // +1.17% before that day's change of the steps; +0.38% with Eq. 6 on 4.01 l0, the default
  // until 2026-12-20).
  RecordProperty("pressure_error", std::to_string(record.error));
  EXPECT_NEAR(record.error, 0.0, 0.05);
  // Steady from step to step: half the change between successive steps, RMS, stays under 2% of
  // rho g h (0.19% measured on one and on two threads, 0.194 / 0.193%; 0.22% before, 0.24% with Eq.
  // 6 on 4.01 l0; with Eq. 6, Eq. 4's gradient and divergence_relaxation = 0.5 0.50%, and with the
  // paper's unrelaxed source, divergence_relaxation = 1, the probe flipped by 3.7% every step and
  // the bottom particles by 20%).
  RecordProperty("pressure_flip", std::to_string(record.flip));
  EXPECT_LT(record.flip, 0.02);

  // Pressure grows with depth: layer averages of the interior pressure, 5 l0 thick, decrease
  // upward; and no fluid particle has left the tank.
  const mps::Particles& ps = solver.particles();
  std::map<int, std::pair<double, int>> layers;
  for (std::size_t i = ps.first_fluid; i < ps.size(); ++i) {
    const double x = ps.r[0][i], y = ps.r[1][i];
    EXPECT_TRUE(x > 0.0 && x < 0.4 && y > 0.0) << "particle " << i << " at " << x << ", " << y;
    auto& layer = layers[static_cast<int>(y / (5 * l0))];
    layer.first += ps.p[i];
    ++layer.second;
  }
  double above = -1.0;
  for (auto it = layers.rbegin(); it != layers.rend(); ++it) {
    const double mean = it->second.first / it->second.second;
    EXPECT_GT(mean, above) << "layer " << it->first;
    above = mean;
  }
  // Flat surface: the second-highest particle of each column lies within l0 of every other
  // column's on average over the second half second, and within 2 l0 at every step of it: the
  // surface particles wobble by about a spacing, and no water piles up. Regression ceilings
  // (measured 2026-12-22 on one and on two threads: mean 0.59 l0, largest 1.00 l0, alike to 0.001
  // l0; without particle shifting 0.61 and 0.97. The range at the run's end, asserted within l0
  // until then, reads anything from 0.3 to 0.95 l0 as the end time moves).
  RecordProperty("surface_range_mean_l0", std::to_string(record.surface_mean));
  RecordProperty("surface_range_max_l0", std::to_string(record.surface_max));
  EXPECT_LT(record.surface_mean, 1.0);
  EXPECT_LT(record.surface_max, 2.0);
}

// The still tank with an option of the pressure set, probed as above; both figures recorded.
ProbeRecord still_tank_with(const std::function<void(config::Fluid&)>& option) {
  config::Case cfg = load_case(mpsfem::testing::case_path("hydrostatic_tank"));
  option(*cfg.mutable_fluid());
  mps::Solver solver(cfg, mps::build_scene(cfg, mpsfem::testing::case_path("hydrostatic_tank")));
  const ProbeRecord record = run_and_probe(cfg, solver);
  ::testing::Test::RecordProperty("pressure_error", std::to_string(record.error));
  ::testing::Test::RecordProperty("pressure_flip", std::to_string(record.flip));
  return record;
}

// Khayyer & Gotoh 2010's higher-order Laplacian on the gradient's support (re = 2.1 l0, the
// default since 2026-12-20, set here all the same) needs no relaxation of the source in still
// water: the paper's source (divergence_relaxation 1), where
// Eq. 6 on its 4.01 l0 flips by 4.9% (with Eq. 4's gradient). Against rho g h within 2% (+1.08%
// measured on one and on two threads alike, 2026-12-22; +1.18% before that day's change of the
// steps; -0.14% with Eq. 4's gradient); the flip below 1% (0.34% on one and two threads, 0.49%
// before; 0.26% with Eq. 4's).
TEST(Hydrostatic, HigherOrderLaplacianOnTheGradientSupportHoldsStillWaterUnrelaxed) {
  const ProbeRecord record = still_tank_with([](config::Fluid& f) {
    f.set_laplacian_form(config::Fluid::HIGHER_ORDER);
    f.set_laplacian_radius(2.1);
    f.set_divergence_relaxation(1.0);
    f.set_divergence_relaxation_time(0.0);  // the paper's weights, per step
    f.set_density_relaxation_time(0.0);
  });
  EXPECT_NEAR(record.error, 0.0, 0.02);
  EXPECT_LT(record.flip, 0.01);
}

// Khayyer & Gotoh's corrective matrix on the default gradient keeps still water at rho g h: within
// 3% (-0.69% measured on two threads, -0.74% on one, 2026-12-22; -0.64% before that day's change of
// the steps; -1.27% with Eq. 6 on 4.01 l0, the default until 2026-12-20; +1.23% uncorrected),
// its flip below 0.5% of rho g h, issue 16's bound (0.16% on two threads, 0.15% on one; 0.15%
// before; 0.33% with Eq. 6; 0.19% uncorrected).
TEST(Hydrostatic, CorrectedGradientHoldsStillWater) {
  const ProbeRecord record =
      still_tank_with([](config::Fluid& f) { f.set_gradient_correction(true); });
  EXPECT_NEAR(record.error, 0.0, 0.03);
  EXPECT_LT(record.flip, 0.005);
}

// Khayyer & Gotoh 2011's error-compensating source (fluid.error_compensating_source) in place
// of Eq. 8's relaxed weights holds still water unrelaxed: against rho g h within 1% (-0.19%
// measured on two threads, -0.18% on one, 2026-12-22; -0.17% before that day's change of the
// steps), the flip below 1% (0.47% on two threads, 0.50% on one; 0.50% before: under issue 16's
// 0.5%, which the defaults meet with 0.19%). Next to a moving body its unrelaxed divergence term
// flips the load by half its mean (docs/validation.md, "The error-compensating source"): an option,
// not the default.
TEST(Hydrostatic, ErrorCompensatingSourceHoldsStillWater) {
  const ProbeRecord record =
      still_tank_with([](config::Fluid& f) { f.set_error_compensating_source(true); });
  EXPECT_NEAR(record.error, 0.0, 0.01);
  EXPECT_LT(record.flip, 0.01);
}

// Still water 0.3 m deep over a tank floor that rises as a beach at 34 degrees to 0.2 m (an
// obstacle outline on the floor, against the wall; l0 = 10 mm, 1 s), and over the flat floor:
// over the second half second, the mean pressure 50 mm above the slope and the fluid's mean speed.
std::pair<double, double> still_water(bool beach) {
  std::string text = R"(name: "beach" end_time: 1.0 gravity { y: -9.81 }
fluid { density: 1000 l0: 0.01
  tank { lower { x: 0 y: 0 } upper { x: 0.6 y: 0.5 } }
  water { lower { x: 0 y: 0 } upper { x: 0.6 y: 0.3 } }
)";
  if (beach)
    text +=
        "  obstacle_outlines { points { x: 0.3 y: 0 } points { x: 0.6 y: 0 } "
        "points { x: 0.6 y: 0.2 } }\n";
  text += "}\n";
  const config::Case cfg = parse_case(text, "beach.case");
  mps::Solver solver(cfg, mps::build_scene(cfg, "beach.case"));
  double p_sum = 0.0, speed_sum = 0.0;
  int count = 0;
  mpsfem::testing::run_fluid(cfg, solver, [&](const mps::Solver& s) {
    if (s.time() < 0.5) return;
    p_sum += s.probe_pressure(0.45, 0.15);
    const mps::Particles& ps = s.particles();
    double speed = 0.0;
    for (std::size_t i = ps.first_fluid; i < ps.size(); ++i)
      speed += std::hypot(ps.u[0][i], ps.u[1][i]);
    speed_sum += speed / static_cast<double>(ps.size() - ps.first_fluid);
    ++count;
  });
  return {p_sum / count / (1000.0 * 9.81 * 0.15), speed_sum / count};
}

// The pressure over the slope within 3% of rho g h (measured +1.1% on two threads; the flat
// floor's +2.3% at the same point) and the water as still as over the flat floor, within 30%
// (measured 0.0513 m/s against 0.0486, the lattice's settling).
TEST(Hydrostatic, WaterOverASlopedBeachStaysHydrostatic) {
  const auto [p_beach, speed_beach] = still_water(true);
  const auto [p_flat, speed_flat] = still_water(false);
  EXPECT_NEAR(p_beach, 1.0, 0.03);
  EXPECT_LT(speed_beach, 1.3 * speed_flat);
}

}  // namespace
