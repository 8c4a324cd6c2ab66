// The water entry of wedges through the three processes, at the coarse resolutions of the test
// suite: a rigid 30 degree wedge (fluid_mps with structure_rigid on body.polygon, l0 = 2 mm,
// V t = 10 l0 at the end) against the similarity solution (Zhao & Faltinsen 1993;
// docs/reference/wedge_similarity.csv), driven at constant speed and falling freely; and the
// elastic aluminium wedge after Scolan (2004) (structure_fem frames along body.strip, l0 = 10 mm)
// against the published solutions (docs/reference/elastic_wedge_scolan_2004.csv).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "tests/support/coupled_run.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/edited_case.hpp"
#include "tests/support/snapshot_reader.hpp"

namespace {

using mpsfem::testing::Columns;
using mpsfem::testing::read_csv;

// The similarity solution at 30 degrees deadrise: Cf of F = Cf rho V^3 t, the peak Cp.
constexpr double kCf = 13.83, kCpMax = 6.93;
constexpr double kRho = 1000.0, kV = 10.0, kLevel = 0.4, kL0 = 0.002;
const double kBeta = std::numbers::pi / 6;

mpsfem::testing::CoupledRun run_case(const std::string& file, const std::string& tag) {
  auto r = mpsfem::testing::launch(file, "fluid_mps", "structure_rigid", tag);
  EXPECT_EQ(r.coupler->wait(300), 0) << r.coupler->log();
  EXPECT_EQ(r.fluid->wait(10), 0) << r.fluid->log();
  EXPECT_EQ(r.structure->wait(10), 0) << r.structure->log();
  return r;
}

const std::string kCase =
    std::string(MPSFEM_SOURCE_DIR) + "/cases/wedge_30deg_constant_speed_coarse.case";

TEST(WedgeEntry, ForcedWedgeCarriesTheSimilarityForceAndPressure) {
  const auto r = run_case(kCase, "wedge_30deg");
  const Columns f = read_csv(r.out + "/fluid_series.csv");
  const auto &t = f.at("t"), &fy = f.at("fy_wedge"), &fx = f.at("fx_wedge");
  const double end = t.back();
  // Cf: the least-squares slope of F against rho V^3 t over the second half (the first holds the
  // start, the keel a few l0 deep). Similarity 13.83; measured 12.56 (-9.2%) on two threads and
  // one at this resolution (V t = 10 l0 at the end; at 1 and 0.5 mm the validation runs come
  // within a few percent: docs/validation.md); the tolerance of 12% is a regression bound at 2 mm.
  // A symmetric wedge takes no mean side force: the mean of fx is under 1% of fy's (measured
  // 4e-7: rounding).
  double tf = 0.0, tt = 0.0, side = 0.0, lift = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= 0.5 * end) {
      tf += t[k] * fy[k];
      tt += t[k] * t[k];
      side += fx[k];
      lift += fy[k];
    }
  const double cf = tf / tt / (kRho * kV * kV * kV);
  EXPECT_NEAR(cf, kCf, 0.12 * kCf);
  EXPECT_LT(std::fabs(side), 0.01 * lift);

  // The pressure along the flanks over the second half, in bins of 0.05 in z / (V t): a
  // plateau as high as 75% of the similarity's peak or more (measured: the largest bin 5.71, 82%
  // of 6.93; the coarse run does not resolve the peak at the spray root, 0.424 V t above the
  // water: docs/validation.md), wet at the peak's height and dry above the theory's spray root
  // (Wagner's root (pi/2 - 1) V t = 0.57 V t).
  std::map<int, std::pair<double, int>> bins;
  for (const auto& s : mpsfem::testing::read_snapshots(r.out + "/surface.h5", {"p", "normal"})) {
    if (s.time < 0.5 * end) continue;
    const auto &p = s.fields.at("p"), &n = s.fields.at("normal");
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double ny = n[3 * k + 1];
      if (ny > -0.1) continue;  // the flanks face down
      const double zeta = (s.y[k] + 0.5 * kL0 * ny - kLevel) / (kV * s.time);
      auto& [sum, count] = bins[static_cast<int>(std::floor(zeta / 0.05))];
      sum += p[k] / (0.5 * kRho * kV * kV);
      ++count;
    }
  }
  double cp_max = 0.0;
  auto cp_at = [&](double zeta) {
    const auto& [sum, count] = bins[static_cast<int>(std::floor(zeta / 0.05))];
    return count > 0 ? sum / count : 0.0;
  };
  for (const auto& [b, v] : bins) cp_max = std::max(cp_max, v.first / v.second);
  EXPECT_GT(cp_max, 0.75 * kCpMax);
  EXPECT_LT(cp_max, 1.1 * kCpMax);
  EXPECT_GT(cp_at(0.4), 0.4 * cp_max);   // wet at the peak's height (measured 0.59 of the largest)
  EXPECT_LT(cp_at(0.75), 0.1 * cp_max);  // dry above the spray root (measured 0.00)

  // What the structure received along its surface (structure_surface.h5, at the fluid's snapshot
  // steps) is the fluid's face pressure through KFBI, whose nodes here are the wall particles: at
  // every snapshot both files hold, within 2% of the largest pressure (measured 0.9%).
  const auto fluid = mpsfem::testing::read_snapshots(r.out + "/surface.h5", {"p"});
  const auto received = mpsfem::testing::read_snapshots(r.out + "/structure_surface.h5", {"p"});
  ASSERT_GE(received.size(), fluid.size() - 1);  // the fluid's last is at the end time
  for (std::size_t k = 1; k < received.size(); ++k) {
    ASSERT_DOUBLE_EQ(received[k].time, fluid[k].time);
    const auto &a = received[k].fields.at("p"), &b = fluid[k].fields.at("p");
    ASSERT_EQ(a.size(), b.size());
    double largest = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      largest = std::max(largest, b[i]);
      worst = std::max(worst, std::fabs(a[i] - b[i]));
    }
    EXPECT_LT(worst, 0.02 * largest) << "t = " << fluid[k].time;
  }
}

// The same wedge falling freely from 10 m/s, as light as its final added mass (M = Cf rho h^2 / 2
// at h = 20 mm): momentum theory with the similarity solution's added mass, m_a(h) = Cf rho h^2 /
// 2 (the impulse of the constant-speed force), gives V(h) = V0 / (1 + m_a(h) / M). Past the
// start (h > 5 l0) the run is 1-6% faster than that (worst 5.9% on two threads and on one:
// the coarse force is 9% low); the tolerance 8% is theirs with a margin.
TEST(WedgeEntry, FallingWedgeSlowsAsMomentumTheoryWithTheSimilarityAddedMass) {
  // Density 285 kg/m^3 over the section's 0.009722 m^2: M = 2.771 kg/m.
  const auto file = mpsfem::testing::edited_case(kCase, "wedge_30deg_fall",
                                                 {{"forced_motion: true", "forced_motion: false"},
                                                  {"density: 1000 fix_x", "density: 285 fix_x"},
                                                  {"end_time: 0.002", "end_time: 0.0027"}});
  const auto r = run_case(file.path, "wedge_30deg_fall");
  const Columns s = read_csv(r.out + "/structure_series.csv");
  const double mass = 285.0 * (0.18 * 0.028 + 0.5 * 0.18 * 0.09 * std::tan(kBeta));
  double worst = 0.0;
  for (std::size_t k = 0; k < s.at("t").size(); ++k) {
    const double h = s.at("penetration")[k];
    if (h < 5 * kL0) continue;  // past the start's transient
    const double theory = kV / (1.0 + kCf * kRho * h * h / 2.0 / mass);
    worst = std::max(worst, std::fabs(-s.at("vy")[k] - theory) / theory);
  }
  EXPECT_LT(worst, 0.08);
}

// A series of docs/reference/elastic_wedge_scolan_2004.csv at time t (linear between its points).
double scolan(const std::string& series, double t) {
  std::ifstream in(std::string(MPSFEM_SOURCE_DIR) +
                   "/docs/reference/elastic_wedge_scolan_2004.csv");
  std::vector<std::pair<double, double>> pts;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(series + ",", 0) != 0) continue;
    std::istringstream fields(line.substr(series.size() + 1));
    double a = 0.0, b = 0.0;
    char comma = 0;
    fields >> a >> comma >> b;
    pts.emplace_back(a, b);
  }
  for (std::size_t k = 1; k < pts.size(); ++k)
    if (pts[k - 1].first <= t && t <= pts[k].first)
      return pts[k - 1].second + (pts[k].second - pts[k - 1].second) * (t - pts[k - 1].first) /
                                     (pts[k].first - pts[k - 1].first);
  ADD_FAILURE() << series << " does not cover t = " << t;
  return 0.0;
}

// The elastic wedge at l0 = 10 mm (a quarter of the panel's thickness, V t = 7.5 l0 at the end):
// the keel's pressure while the panel wets (0.25-1.75 ms; Scolan's analytical mean 6.51 MPa,
// measured 6.35, -2.5%: within 15%), the spray root's arrival at x = 0.45 m (analytical 1.90 ms,
// measured 1.97: within 0.15 ms) and the mid-panel deflection at 2 ms (analytical 10.15 mm,
// measured 8.29, -18%: the coarse wetting lags; within 30%, a regression bound at this
// resolution; the 5 mm run is in docs/validation.md).
TEST(WedgeEntry, ElasticWedgeDeflectsAndIsLoadedAsThePublishedSolutions) {
  const std::string file =
      std::string(MPSFEM_SOURCE_DIR) + "/cases/wedge_elastic_scolan_coarse.case";
  auto r = mpsfem::testing::launch(file, "fluid_mps", "structure_fem", "wedge_elastic");
  EXPECT_EQ(r.coupler->wait(300), 0) << r.coupler->log();
  EXPECT_EQ(r.fluid->wait(10), 0) << r.fluid->log();
  EXPECT_EQ(r.structure->wait(10), 0) << r.structure->log();
  const Columns f = read_csv(r.out + "/fluid_series.csv");
  const Columns s = read_csv(r.out + "/structure_series.csv");
  double sum = 0.0, reference = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < f.at("t").size(); ++k)
    if (f.at("t")[k] >= 0.25e-3 && f.at("t")[k] <= 1.75e-3) {
      sum += f.at("ps_A")[k];
      reference += scolan("pressure_A_analytical", f.at("t")[k]);
      ++count;
    }
  ASSERT_GT(count, 10);
  EXPECT_NEAR(sum / count, reference / count, 0.15 * reference / count);
  const auto& pc = f.at("ps_C");
  const auto wet = std::find_if(pc.begin(), pc.end(), [](double p) { return p > 5e6; });
  ASSERT_NE(wet, pc.end());
  EXPECT_NEAR(f.at("t")[wet - pc.begin()], 1.90e-3, 0.15e-3);
  const auto& t = s.at("t");
  const std::size_t at = std::lower_bound(t.begin(), t.end(), 2.0e-3) - t.begin();
  ASSERT_LT(at, t.size());
  EXPECT_NEAR(s.at("dn_B")[at], scolan("deflection_B_analytical", 2.0e-3),
              0.3 * scolan("deflection_B_analytical", 2.0e-3));
}

}  // namespace
