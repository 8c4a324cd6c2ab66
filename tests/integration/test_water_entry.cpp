// Water entry of the paper's cylinder through the three processes, at the coarse resolution of
// the test suite (l0 = 8 mm): fluid_mps with structure_rigid, and with structure_fem.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

#include "tests/support/coupled_run.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/edited_case.hpp"

namespace {

using mpsfem::testing::Columns;
using mpsfem::testing::read_csv;

const std::string kCases = std::string(MPSFEM_SOURCE_DIR) + "/cases/";
constexpr double kRho = 1000.0, kR = 0.055, kV0 = 2.955;

struct Result {
  Columns structure, coupler, fluid;
  mpsfem::testing::CoupledRun run;  // its output is removed at the end of a passing test
};

Result run_file(const std::string& file, const std::string& structure, const std::string& tag) {
  auto r = mpsfem::testing::launch(file, "fluid_mps", structure, tag);
  EXPECT_EQ(r.coupler->wait(300), 0) << r.coupler->log();
  EXPECT_EQ(r.fluid->wait(10), 0) << r.fluid->log();
  EXPECT_EQ(r.structure->wait(10), 0) << r.structure->log();
  Columns s = read_csv(r.out + "/structure_series.csv"),
          c = read_csv(r.out + "/coupler_series.csv"), f = read_csv(r.out + "/fluid_series.csv");
  return {std::move(s), std::move(c), std::move(f), std::move(r)};
}

Result run(const std::string& name, const std::string& structure) {
  return run_file(kCases + name + ".case", structure, name);
}

// The case `name` with each `from` of its text replaced by `to`, run as `name`_`tag`.
Result run_variant(const std::string& name, const std::string& structure, const std::string& tag,
                   const std::vector<std::pair<std::string, std::string>>& edits) {
  const auto file = mpsfem::testing::edited_case(kCases + name + ".case", name + "_" + tag, edits);
  return run_file(file.path, structure, name + "_" + tag);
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

// KFBI (Eq. 26) loses under 1% of the fluid's force (0.31% measured on the rigid cylinder, 0.38%
// on the E = 1 GPa shell integrated along its segments as structure_fem does; 0.31-0.46% with
// Eq. 4's gradient and pointwise sums), checked on every
// coupling step with a load above 10 N, of which there must be `loaded` at least (of 250 in a
// 0.1 s run: the rigid cylinders are loaded in all after contact, the coarse E = 1 GPa shell in
// 92-96, its ringing lifting it off the water between slaps).
void expect_forces_balance(const Columns& c, int at_least) {
  double worst = 0.0;
  int loaded = 0;
  for (std::size_t i = 0; i < c.at("mismatch").size(); ++i)
    if (std::fabs(c.at("fy_fluid")[i]) > 10.0) {
      worst = std::max(worst, c.at("mismatch")[i]);
      ++loaded;
    }
  ::testing::Test::RecordProperty("worst_force_mismatch", std::to_string(worst));
  EXPECT_GE(loaded, at_least);
  EXPECT_LT(worst, 0.01);
}

// The slam coefficient Cs averaged over l0 / V0 (the time the body takes to travel one particle
// spacing; the average keeps the impulse), as scripts/report computes it: the largest mean over
// any window of that length ending up to s/D = 0.25. The moving average is piecewise linear in
// the window's end, so its corners, the step ends and the step ends plus the window, hold it.
double windowed_slam_peak(const Columns& s, double l0) {
  const auto& t = s.at("t");
  const auto& cd = s.at("cd");
  const auto& pen = s.at("penetration");
  const double window = l0 / kV0;
  std::vector<double> impulse(t.size(), 0.0);  // of cd to t[k], cd[k] held over (t[k-1], t[k]]
  for (std::size_t k = 1; k < t.size(); ++k)
    impulse[k] = impulse[k - 1] + cd[k] * (t[k] - t[k - 1]);
  auto step_of = [&](double x) {  // the step that holds x
    return std::min<std::size_t>(std::lower_bound(t.begin(), t.end(), x) - t.begin(), t.size() - 1);
  };
  auto impulse_to = [&](double x) {
    const std::size_t k = step_of(x);
    return k > 0 ? impulse[k - 1] + cd[k] * (x - t[k - 1]) : 0.0;
  };
  double peak = 0.0;
  for (double end : t)
    for (double x : {end, end + window}) {
      if (x - window < t.front() - 1e-12 || x > t.back() || pen[step_of(x)] > 0.25 * 2 * kR)
        continue;
      peak = std::max(peak, (impulse_to(x) - impulse_to(x - window)) / window);
    }
  return peak;
}

// Pressure noise: past the slam (0.2 < s/D < 0.7) the fluid's own force on the body (before the
// coupler's relaxation) changes from step to step by less than a quarter of its mean, and no
// step is unloaded (8 mm: 8.3% and none measured, on one and on two threads, 2026-12-22; 8.2%
// before that day's change of the steps; 9.3% with Eq. 6's
// Laplacian on 4.01 l0, the default until 2026-12-20, 13.2% with that and Eq. 8's weights per
// step instead of per unit time, and with
// divergence_relaxation = 0.5 48% of the mean, the over-corrected projection flipping the
// pressure next to the body).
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
  ::testing::Test::RecordProperty("load_change", std::to_string(change / sum));
  ::testing::Test::RecordProperty("unloaded_steps", unloaded);
  EXPECT_LT(change, 0.25 * sum) << "mean step-to-step change " << change / count << " N/m, mean "
                                << sum / count << " N/m";
  EXPECT_EQ(unloaded, 0);
}

TEST(WaterEntryRigid, HalfBuoyantCylinderSlowsAsMomentumTheoryBrackets) {
  const Result r = run("water_entry_rigid_half_buoyant_coarse", "structure_rigid");
  expect_between_momentum_bounds(r.structure, 4.752);
  expect_forces_balance(r.coupler, 200);
  expect_steady_load(r);
  // The slam is resolved in time: several coupling steps above half the peak force.
  const auto& cd = r.structure.at("cd");
  const double peak = *std::max_element(cd.begin(), cd.end());
  EXPECT_GE(std::count_if(cd.begin(), cd.end(), [&](double c) { return c > 0.5 * peak; }), 3);
  // The windowed slam peak (docs/validation.md) lies below Wagner's 2 pi, the upper bound of any
  // average of the slam, and above half von Karman's pi: at 8 mm the window (2.7 ms) outlasts
  // the slam's rise, which averages the peak down (2.08 on one and on two threads, measured
  // 2026-12-22; 1.86 over windows tiled from the run's start, the definition until then; at 2 mm
  // docs/validation.md has it between pi and 2 pi).
  RecordProperty("depth_mm", std::to_string(1e3 * r.structure.at("penetration").back()));
  const double windowed = windowed_slam_peak(r.structure, 0.008);
  RecordProperty("windowed_slam_peak", std::to_string(windowed));
  EXPECT_LT(windowed, 2.0 * std::numbers::pi);
  EXPECT_GT(windowed, 0.5 * std::numbers::pi);
}

TEST(WaterEntryRigid, NeutralBuoyantCylinderPenetratesDeeper) {
  const Result r = run("water_entry_rigid_neutral_buoyant_coarse", "structure_rigid");
  expect_between_momentum_bounds(r.structure, 9.503);
  const Result half = run("water_entry_rigid_half_buoyant_coarse", "structure_rigid");
  EXPECT_GT(r.structure.at("penetration").back(), half.structure.at("penetration").back());
}

// At constant speed the water's momentum is the added mass's, m_a(s) V: the impulse of the load
// up to s/D = 0.1 lies between von Karman's and 1.25 times Wagner's (measured: 0.56 Wagner on one
// and on two threads at the case's 2e-4 s, 0.58 at 4e-4 s, von Karman's being 0.5; 0.71 with
// Eq. 6's Laplacian on 4.01 l0, the default until 2026-12-20, 0.99 with that and
// divergence_relaxation = 0.5; the paper's unrelaxed source gives 1.27 and fails). Past the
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
  RecordProperty("impulse_over_wagner", std::to_string(impulse / (added_mass(s, true) * kV0)));
  EXPECT_GT(impulse, added_mass(s, false) * kV0);
  EXPECT_LT(impulse, 1.25 * added_mass(s, true) * kV0);
  EXPECT_GT(after, 10);
  EXPECT_EQ(unloaded, 0);
}

// With the body's motion prescribed there is nothing to iterate: the implicit scheme takes each
// step at its first iteration and must give the explicit scheme's load, to rounding. Its state is
// the body's at the step's end, the explicit one's at the step's start (docs/protocol.md); read as
// a start, the body entered the water one step early (measured before the fix: the load of each
// step was the explicit run's of the next, 0.71 against 0.18 of rho V0^2 R at the first).
// Through the slam (four windows of l0 / V0).
// The coupling line of a case stepping at `max_dt`, and the same with the implicit scheme.
std::pair<std::string, std::string> implicit_at(const std::string& max_dt) {
  return {"coupling { max_dt: " + max_dt + " }",
          "coupling { max_dt: " + max_dt + " scheme: IMPLICIT }"};
}

TEST(WaterEntryRigid, ForcedEntryLoadIsTheSameWithTheImplicitScheme) {
  const std::string name = "water_entry_rigid_constant_velocity_coarse";
  const std::pair<std::string, std::string> end{"end_time: 0.03", "end_time: 0.012"};
  const Result exp = run_variant(name, "structure_rigid", "explicit", {end});
  const Result imp = run_variant(name, "structure_rigid", "implicit", {end, implicit_at("0.0002")});
  const auto &fe = exp.structure.at("fy"), &fi = imp.structure.at("fy");
  ASSERT_EQ(fi.size(), fe.size());
  const double peak = *std::max_element(fe.begin(), fe.end());
  EXPECT_GT(peak, 2.0 * kRho * kV0 * kV0 * kR);  // the slam is in the compared steps
  double worst = 0.0;
  for (std::size_t i = 0; i < fe.size(); ++i) worst = std::max(worst, std::fabs(fi[i] - fe[i]));
  RecordProperty("worst_difference_over_peak", std::to_string(worst / peak));
  EXPECT_LT(worst, 1e-9 * peak);
  for (double k : imp.coupler.at("iterations")) EXPECT_EQ(k, 1.0);
}

// The largest radial displacement of a shell node from the centroid, and the largest change of
// the vertical diameter.
double largest_radial(const Columns& s) {
  const auto& r = s.at("max_radial_dev");
  return *std::max_element(r.begin(), r.end());
}
double largest_flattening(const Columns& s) {
  const auto& d = s.at("d_vertical");
  return -*std::min_element(d.begin(), d.end());
}

// Table 3's shell at E = 1 GPa of frames and of plane elements (one layer of incompatible-mode
// quads: no beam assumption): it compresses vertically and widens horizontally, subcycling below
// its own limit (Eqs. 21-22), and the two element families agree on the flattening, the largest
// radial displacement and the depth within 3% (measured: 11.28 / 11.31 mm, 6.37 / 6.36 mm,
// 106.6 / 107.4 mm, within 0.8%, on one and on two threads; 106.8 / 106.8 mm without particle
// shifting; with Eq. 6's Laplacian on 4.01 l0, the default until 2026-12-20, 11.63 / 11.64,
// 6.82 / 6.82 and 98.4 / 98.6 mm; docs/validation.md).
TEST(WaterEntryElastic, ShellOfFramesDeformsLikeTheShellOfPlaneElements) {
  const Result frames = run("water_entry_elastic_e1_frame_coarse", "structure_fem");
  const Result plane = run("water_entry_elastic_e1_plane_coarse", "structure_fem");
  for (const Result* r : {&frames, &plane}) {
    expect_forces_balance(r->coupler, 80);
    const auto& dv = r->structure.at("d_vertical");
    const auto i = std::min_element(dv.begin(), dv.end()) - dv.begin();
    EXPECT_LT(dv[i], -0.005);
    EXPECT_GT(r->structure.at("d_horizontal")[i], 0.005);
    EXPECT_GT(r->coupler.at("subcycles").front(), 1.0);
  }
  RecordProperty("flattening_mm", std::to_string(1e3 * largest_flattening(frames.structure)) + " " +
                                      std::to_string(1e3 * largest_flattening(plane.structure)));
  RecordProperty("radial_mm", std::to_string(1e3 * largest_radial(frames.structure)) + " " +
                                  std::to_string(1e3 * largest_radial(plane.structure)));
  EXPECT_NEAR(largest_flattening(plane.structure), largest_flattening(frames.structure),
              0.03 * largest_flattening(frames.structure));
  EXPECT_NEAR(largest_radial(plane.structure), largest_radial(frames.structure),
              0.03 * largest_radial(frames.structure));
  const double depth = frames.structure.at("penetration").back();
  RecordProperty("depth_mm", std::to_string(1e3 * depth) + " " +
                                 std::to_string(1e3 * plane.structure.at("penetration").back()));
  EXPECT_NEAR(plane.structure.at("penetration").back(), depth, 0.03 * depth);
}

// The same plane-element shell meshed by Gmsh (cases/shell_gmsh.geo, read through Gmsh's API;
// the fluid's body the mesh's outline, thinned to l0) enters as the built-in one: the first
// slam's vertical flattening within 3% (measured -0.7%) and the centre's descent at 0.05 and
// 0.1 s within 4% (measured +2.3% and +2.2% on two threads and on one: the outline is a polygon
// of 43 sides at l0 = 8 mm).
TEST(WaterEntryElastic, ShellMeshedByGmshEntersAsTheBuiltInShell) {
  const Result gmsh = run("water_entry_elastic_e1_gmsh_coarse", "structure_fem");
  const Result plane = run("water_entry_elastic_e1_plane_coarse", "structure_fem");
  const Columns& g = gmsh.structure;
  const Columns& p = plane.structure;
  double flat_g = 0.0, flat_p = 0.0;
  for (std::size_t k = 0; k < g.at("t").size() && g.at("t")[k] < 0.02; ++k)
    flat_g = std::min(flat_g, g.at("dy_top")[k] - g.at("dy_keel")[k]);
  for (std::size_t k = 0; k < p.at("t").size() && p.at("t")[k] < 0.02; ++k)
    flat_p = std::min(flat_p, p.at("d_vertical")[k]);
  EXPECT_LT(flat_p, -0.005);
  EXPECT_NEAR(flat_g, flat_p, 0.03 * std::fabs(flat_p));
  for (const double when : {0.05, 0.1}) {
    const double descent_g = 0.363 - at_time(g.at("t"), g.at("y"), when);
    const double descent_p = 0.363 - at_time(p.at("t"), p.at("y"), when);
    EXPECT_NEAR(descent_g, descent_p, 0.04 * descent_p) << "t = " << when;
  }
}

// The slam is an impulse shorter than a quarter period of the shell's n = 2 mode, so the ring
// answers like a struck oscillator: amplitude I / (m omega) with omega ~ sqrt(E), the largest
// radial displacement ~ E^-1/2. Across the coarse stiffness series (Fig. 13: E = 0.1, 0.2, 0.5,
// 0.9, 1 GPa) the least-squares slope of log(displacement) against log(E) lies within 0.15 of
// -1/2 (-0.595 measured on two threads, -0.555 with Eq. 6's Laplacian on 4.01 l0, the default
// until 2026-12-20), and the displacement falls with E at every
// step (2 mm: slopes -0.59 and -0.42 over the soft and stiff halves, docs/validation.md).
TEST(WaterEntryElastic, LargestRadialDisplacementFallsLikeTheInverseSquareRootOfE) {
  const std::vector<std::pair<double, std::string>> series = {
      {1e8, "e01"}, {2e8, "e2e8"}, {5e8, "e5e8"}, {9e8, "e9e8"}, {1e9, "e1"}};
  std::vector<double> x, y;
  for (const auto& [E, tag] : series) {
    const Result r = run("water_entry_elastic_" + tag + "_frame_coarse", "structure_fem");
    x.push_back(std::log(E));
    y.push_back(std::log(largest_radial(r.structure)));
    if (y.size() > 1) {
      EXPECT_LT(y.back(), y[y.size() - 2]) << "E = " << E;
    }
  }
  const double n = x.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  ::testing::Test::RecordProperty("slope", std::to_string(slope));
  EXPECT_NEAR(slope, -0.5, 0.15);
}

// The rigid limit: a steel shell (E = 200 GPa) of the rigid cylinder's mass, through
// structure_fem, penetrates like structure_rigid's cylinder to 2% from 20 ms on (at most 0.76%
// measured on one and on two threads, 0.50% with Eq. 6's Laplacian on 4.01 l0, the default until
// 2026-12-20), and stays round (0.09 mm, against 11 mm at E = 1 GPa).
TEST(WaterEntryElastic, SteelShellEntersLikeTheRigidCylinder) {
  const Result shell = run("water_entry_elastic_e200_frame_coarse", "structure_fem");
  const Result rigid = run("water_entry_rigid_half_buoyant_coarse", "structure_rigid");
  const auto& ts = shell.structure.at("t");
  const auto& ps = shell.structure.at("penetration");
  int checked = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (ts[i] < 0.02) continue;
    const double rigid_depth =
        at_time(rigid.structure.at("t"), rigid.structure.at("penetration"), ts[i]);
    EXPECT_NEAR(ps[i], rigid_depth, 0.02 * rigid_depth) << "t = " << ts[i];
    worst = std::max(worst, std::fabs(ps[i] / rigid_depth - 1.0));
    ++checked;
  }
  RecordProperty("worst_depth_difference", std::to_string(worst));
  EXPECT_GT(checked, 100);
  const auto& dv = shell.structure.at("d_vertical");
  RecordProperty("flattening_mm", std::to_string(1e3 * largest_flattening(shell.structure)));
  EXPECT_LT(-*std::min_element(dv.begin(), dv.end()), 0.0005);
}

// The soft shell (E = 0.1 GPa) is the strongly coupled one of the series: the water it pushes
// aside outweighs it, and the paper's staggered step lets its load swing from step to step past
// the slam (mean change 0.34 of the mean load, measured 2026-12-22; 0.33 before that day's change
// of the steps; 0.27 with Eq. 6's Laplacian on 4.01 l0, the default until 2026-12-20). The
// implicit scheme (IQN-ILS with the defaults) iterates each step to a consistent interface: the
// change falls to 0.15, at 3.65 iterations a step (1 of 250 at the 30-iteration limit; 3.58-3.79
// and 0-2 over perturbed runs: the steps changed or the CFL number moved by up to 1%), and the
// entry itself is the same (depth 94.0 against 92.9 mm, largest radial displacement 25.2
// against 25.2 mm; measured on one and on two threads; with Eq. 6 0.17, 3.95
// iterations, 93.1 against 91.4 mm). Regression ceilings: the implicit change below 0.2 and
// below 0.7 of the explicit one (measured 0.45; 0.62 with Eq. 6), at most 5 iterations a step on
// average and 3 steps at the limit; depth within 5% and radial displacement within 10% of the
// explicit run's.
double load_swing(const Columns& c) {
  const auto& f = c.at("fy_fluid");
  const auto peak = std::max_element(f.begin(), f.end()) - f.begin();
  double change = 0.0, size = 0.0;
  for (std::size_t i = peak + 1; i + 1 < f.size(); ++i) {
    change += std::fabs(f[i + 1] - f[i]);
    size += std::fabs(f[i]);
  }
  return change / size;
}

TEST(WaterEntryElastic, ImplicitCouplingQuietsTheSoftShellsLoad) {
  const std::string name = "water_entry_elastic_e01_frame_coarse";
  const Result exp = run(name, "structure_fem");
  const Result imp = run_variant(name, "structure_fem", "implicit", {implicit_at("0.0004")});
  const double swing_exp = load_swing(exp.coupler), swing_imp = load_swing(imp.coupler);
  const auto& it = imp.coupler.at("iterations");
  double mean = 0.0;
  int at_limit = 0;
  for (double k : it) {
    mean += k / it.size();
    at_limit += k >= 30;
  }
  RecordProperty("load_swing", std::to_string(swing_exp) + " " + std::to_string(swing_imp));
  RecordProperty("iterations",
                 std::to_string(mean) + " (" + std::to_string(at_limit) + " at the limit)");
  RecordProperty("depth_mm", std::to_string(1e3 * exp.structure.at("penetration").back()) + " " +
                                 std::to_string(1e3 * imp.structure.at("penetration").back()));
  RecordProperty("radial_mm", std::to_string(1e3 * largest_radial(exp.structure)) + " " +
                                  std::to_string(1e3 * largest_radial(imp.structure)));
  EXPECT_LT(swing_imp, 0.2);
  EXPECT_LT(swing_imp, 0.7 * swing_exp);
  EXPECT_LE(mean, 5.0);
  EXPECT_LE(at_limit, 3);
  const double depth = exp.structure.at("penetration").back();
  EXPECT_NEAR(imp.structure.at("penetration").back(), depth, 0.05 * depth);
  EXPECT_NEAR(largest_radial(imp.structure), largest_radial(exp.structure),
              0.1 * largest_radial(exp.structure));
}

}  // namespace
