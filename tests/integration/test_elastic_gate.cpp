// The elastic gate dam break (Antoci et al. 2007) through the three processes at the coarse
// resolution of the test suite (l0 = 1.25 mm, 0.18 s): fluid_mps with a co-rotational
// structure_fem gate. One run (about two minutes), checked five ways.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/coupled_run.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/snapshot_reader.hpp"

namespace {

using mpsfem::testing::Columns;
using mpsfem::testing::read_csv;

const std::string kCases = std::string(MPSFEM_SOURCE_DIR) + "/cases/";
// The gate: 0.079 m long, 5 mm thick, its free end 2.5 mm above the floor; rubber E = 12 MPa.
constexpr double kLength = 0.079, kThickness = 0.005, kE = 12e6, kRho = 1000.0, kG = 9.81;
constexpr double kWater = 0.14, kRoot = 0.0815, kFace = 0.1;

// Tip deflection of the linear cantilever under the initial hydrostatic load, depth (h0 + s)
// at a distance s below the clamp: w = q s^2 (3L - s) / (6 EI) integrated over the load.
double static_tip_deflection() {
  const double ei = kE * kThickness * kThickness * kThickness / 12.0;
  const double h0 = kWater - kRoot, L = kLength;
  return kRho * kG / (6.0 * ei) * (h0 * 0.75 * std::pow(L, 4) + 0.55 * std::pow(L, 5));
}

// The free end's horizontal displacement against docs/reference/elastic_gate_antoci_2007_tip.csv
// (Antoci et al. 2007's experiment and published particle solutions, as plotted in Ng et al.
// 2020, Fig. 14; one reading). Measured 2026-12-22 on two threads (one thread in brackets):
// - the rise, where every solution follows the experiment: 1.40 and 3.33 cm at its first two
//   points (1.25 and 3.40 cm at 0.040 and 0.080 s); within 0.3 cm.
// - the SPH-FEM of Yang et al. (2012) and the SPH-VCPM of Ng et al. (2020) over the run (to
//   0.18 s): RMS difference 2.32 and 1.84 mm (2.33, 1.85; 1.6 and 1.2 mm at l0 = 1 mm); within 3
//   mm, under 8% of their peaks. Their peaks, 3.93 and 3.89 cm at 0.120 and 0.116 s; ours 3.60 cm
//   at 0.104 s (3.70 cm at 0.113 s at 1 mm), -7.9% and 0.014 s early: within 12% and 0.03 s of
//   their mean.
// The experiment's gate opens further (4.64 cm at 0.16 s) and stays open near its peak to 0.36 s
// while all these solutions close to 2.5-3.0 cm (docs/validation.md, "The elastic gate against
// the experiment's series", where a 4 MPa gate follows it): that gap is not asserted. By the end
// of the run the gate is closing again, by at least 10%.
void expect_opens_as_the_published_solutions_and_recedes(const Columns& s) {
  const auto& t = s.at("t");
  const auto& dx = s.at("tip_dx");
  std::vector<std::pair<double, double>> run;
  for (std::size_t i = 0; i < t.size(); ++i) run.emplace_back(t[i], dx[i]);
  const std::string file = "elastic_gate_antoci_2007_tip.csv";
  const auto experiment = mpsfem::testing::reference_points(file, "experiment_dx");
  ASSERT_GE(experiment.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
    EXPECT_NEAR(mpsfem::testing::interpolate(run, experiment[k].first), experiment[k].second, 0.003)
        << "at t = " << experiment[k].first;
  double peak_mean = 0.0, t_mean = 0.0;
  for (const std::string key : {"yang_2012_dx", "ng_2020_dx"}) {
    const auto published = mpsfem::testing::reference_points(file, key);
    double sum = 0.0;
    int n = 0;
    for (const auto& [tp, d] : published) {
      if (tp > t.back()) break;
      const double e = mpsfem::testing::interpolate(run, tp) - d;
      sum += e * e;
      ++n;
    }
    ASSERT_GT(n, 10) << key;
    const double rms = std::sqrt(sum / n);
    ::testing::Test::RecordProperty("rms_" + key, std::to_string(rms));
    EXPECT_LT(rms, 0.003) << key;
    const auto top =
        *std::max_element(published.begin(), published.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; });
    peak_mean += 0.5 * top.second;
    t_mean += 0.5 * top.first;
  }
  const auto peak = std::max_element(dx.begin(), dx.end()) - dx.begin();
  ::testing::Test::RecordProperty("peak_dx", std::to_string(dx[peak]));
  ::testing::Test::RecordProperty("peak_t", std::to_string(t[peak]));
  EXPECT_NEAR(dx[peak], peak_mean, 0.12 * peak_mean);
  EXPECT_NEAR(t[peak], t_mean, 0.03);
  EXPECT_LT(dx.back(), 0.9 * dx[peak]);
  // Water's added mass makes the opening slow against the gate's own period (about 0.07 s in
  // air), so the peak stays below the deflection the initial hydrostatic load would give
  // statically (4.45 cm; the head falls while the gate opens).
  EXPECT_LT(dx[peak], static_tip_deflection());
}

// The coupler's mismatch between the fluid's force on the gate and the load the gate receives
// (both on the turned surface): at the free end's corners the KFBI average mixes particles of two
// faces whose pressures differ, so it is larger than the cylinder's (measured here: mean 1.3%,
// largest 2.2%, on two threads; 1.2% and 2.2% with Eq. 6's Laplacian on 4.01 l0; 4.6% at
// l0 = 1 mm). Over the loaded steps the mean
// stays below 2% and the largest below 8%.
void expect_forces_balance(const Columns& c) {
  double sum = 0.0, worst = 0.0;
  int loaded = 0;
  for (std::size_t i = 0; i < c.at("mismatch").size(); ++i) {
    if (std::hypot(c.at("fx_fluid")[i], c.at("fy_fluid")[i]) < 10.0) continue;
    sum += c.at("mismatch")[i];
    worst = std::max(worst, c.at("mismatch")[i]);
    ++loaded;
  }
  ASSERT_GT(loaded, 100);
  ::testing::Test::RecordProperty("mismatch_mean", std::to_string(sum / loaded));
  ::testing::Test::RecordProperty("mismatch_max", std::to_string(worst));
  EXPECT_LT(sum / loaded, 0.02);
  EXPECT_LT(worst, 0.08);
}

void expect_free_end_rises_as_an_inextensible_beam_bends(const Columns& s) {
  const auto& dx = s.at("tip_dx");
  const auto& dy = s.at("tip_dy");
  const auto peak = std::max_element(dx.begin(), dx.end()) - dx.begin();
  EXPECT_GT(dy[peak], 0.0);
  EXPECT_LT(dy[peak], dx[peak]);
  // A bent inextensible cantilever shortens by about 0.6 dx^2 / L (exact for the cubic shape of
  // a tip-loaded one): the co-rotational frames keep the gate's length; within 25%.
  EXPECT_NEAR(dy[peak], 0.6 * dx[peak] * dx[peak] / kLength,
              0.25 * 0.6 * dx[peak] * dx[peak] / kLength);
}

void expect_no_water_across_the_gate(const std::vector<mpsfem::testing::Snapshot>& snapshots) {
  // The fluid solver stops a run in which a fluid particle gets inside the gate (nearer to its
  // ghosts than to its wall layer, checked every step); the run finished. Across the gate,
  // water that leaked under it runs along the floor: none stands downstream of the gate above
  // its mid-height at any snapshot.
  ASSERT_GT(snapshots.size(), 5u);
  const double l0 = 0.00125;
  int checked = 0;
  for (const auto& snap : snapshots) {
    // The gate's particles: the solid ones between the floor and the clamp, right of the water.
    std::vector<std::size_t> gate;
    for (std::size_t i = 0; i < snap.x.size(); ++i)
      if (snap.kind[i] != 0 && snap.y[i] > 0.0 && snap.y[i] < kRoot && snap.x[i] > kFace - l0)
        gate.push_back(i);
    ASSERT_FALSE(gate.empty());
    for (std::size_t i = 0; i < snap.x.size(); ++i) {
      if (snap.kind[i] != 0 || snap.y[i] < 0.5 * kRoot || snap.y[i] > kRoot) continue;
      double right = -1.0;
      for (std::size_t b : gate)
        if (std::fabs(snap.y[b] - snap.y[i]) < l0) right = std::max(right, snap.x[b]);
      if (right < 0.0) continue;
      ++checked;
      EXPECT_LT(snap.x[i], right) << "fluid particle " << i << " at (" << snap.x[i] << ", "
                                  << snap.y[i] << ") downstream of the gate at t = " << snap.time;
    }
  }
  EXPECT_GT(checked, 1000);
}

void expect_column_drains(const Columns& f) {
  const auto& level = f.at("level_left");
  EXPECT_NEAR(level.front(), kWater, 0.00125);  // the column starts full
  EXPECT_LT(level.back(), level.front() - 0.01);
  EXPECT_GT(level.back(), 0.0);
}

TEST(ElasticGate, OpensAndClosesWithoutLettingWaterThrough) {
  auto r = mpsfem::testing::launch(kCases + "elastic_gate_coarse.case", "fluid_mps",
                                   "structure_fem", "elastic_gate");
  ASSERT_EQ(r.coupler->wait(900), 0) << r.coupler->log();
  ASSERT_EQ(r.fluid->wait(10), 0) << r.fluid->log();
  ASSERT_EQ(r.structure->wait(10), 0) << r.structure->log();
  const Columns structure = read_csv(r.out + "/structure_series.csv");
  expect_opens_as_the_published_solutions_and_recedes(structure);
  expect_forces_balance(read_csv(r.out + "/coupler_series.csv"));
  expect_free_end_rises_as_an_inextensible_beam_bends(structure);
  expect_no_water_across_the_gate(mpsfem::testing::read_snapshots(r.out + "/fluid.h5"));
  expect_column_drains(read_csv(r.out + "/fluid_series.csv"));
}

}  // namespace
