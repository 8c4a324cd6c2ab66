// Solids of any outline (common/polygon.hpp): the outline's exact properties, the particle layers
// along it (no gaps, no doubles, area vectors that close), and still water's number density next
// to each kind of corner.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/case_loader.hpp"
#include "common/polygon.hpp"
#include "common/shapes.hpp"
#include "fluid_mps/solver.hpp"

namespace {

using namespace mpsfem;
using geometry::Outline;

// A 30 degree wedge with vertical sides and a deck, keel at the origin: a convex keel of 120
// degrees, knuckles of 120 and deck corners of 90.
const Outline kWedge = {{0, 0},
                        {0.1, 0.1 * std::tan(std::numbers::pi / 6)},
                        {0.1, 0.1},
                        {-0.1, 0.1},
                        {-0.1, 0.1 * std::tan(std::numbers::pi / 6)}};

TEST(Outline, AreaCentroidAndPolarMomentOfARectangleAreExact) {
  const double b = 0.3, h = 0.1;
  const Outline r = {{1, 2}, {1 + b, 2}, {1 + b, 2 + h}, {1, 2 + h}};
  EXPECT_NEAR(geometry::signed_area(r), b * h, 1e-15);
  EXPECT_NEAR(geometry::centroid(r)[0], 1 + b / 2, 1e-14);
  EXPECT_NEAR(geometry::centroid(r)[1], 2 + h / 2, 1e-14);
  EXPECT_NEAR(geometry::polar_moment(r), b * h * (b * b + h * h) / 12, 1e-12 * b * h * b * b);
  EXPECT_NEAR(geometry::perimeter(r), 2 * (b + h), 1e-15);
  Outline clockwise(r.rbegin(), r.rend());
  EXPECT_NEAR(geometry::signed_area(clockwise), -b * h, 1e-15);
}

TEST(Outline, SignedDistanceIsNegativeInside) {
  EXPECT_NEAR(geometry::signed_distance(kWedge, {0, 0.05}), -0.05 * std::cos(std::numbers::pi / 6),
              1e-12);
  EXPECT_NEAR(geometry::signed_distance(kWedge, {0, -0.02}), 0.02, 1e-15);
  EXPECT_NEAR(geometry::signed_distance(kWedge, {0.12, 0.09}), 0.02, 1e-15);
}

TEST(Outline, CrossingEdgesAreFound) {
  EXPECT_FALSE(geometry::self_intersection(kWedge));
  const Outline bow_tie = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  const auto crossing = geometry::self_intersection(bow_tie);
  ASSERT_TRUE(crossing);
  EXPECT_EQ(crossing->first, 0);
  EXPECT_EQ(crossing->second, 2);
  // An edge that turns straight back along its neighbour.
  EXPECT_TRUE(geometry::self_intersection({{0, 0}, {1, 0}, {0.5, 0}, {0.5, 1}}));
}

// The layers of a solid: consecutive points at most about l0 apart and none closer than l0 / 2
// (no gap the water can pass, no doubled particle), each at its depth, and area vectors that add
// up to zero (a uniform pressure has no resultant) and to the outline's length edge by edge.
void expect_layers(const Outline& v, double l0) {
  Eigen::Vector2d closure = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k) {
    const double depth = (k + 0.5) * l0;
    const geometry::Layer layer = geometry::inner_layer(v, depth, l0);
    ASSERT_GT(layer.points.size(), 3u);
    const std::size_t m = layer.points.size();
    double widest = 0.0, closest = 1e9;
    for (std::size_t i = 0; i < m; ++i) {
      const auto& a = layer.points[i];
      const auto& b = layer.points[(i + 1) % m];
      widest = std::max(widest, std::hypot(b[0] - a[0], b[1] - a[1]));
      for (std::size_t j = i + 1; j < m; ++j)
        closest =
            std::min(closest, std::hypot(layer.points[j][0] - a[0], layer.points[j][1] - a[1]));
      EXPECT_LE(geometry::signed_distance(v, a), -(depth - 1e-12))
          << "layer " << k << " point " << i;
      if (k == 0) closure += Eigen::Vector2d(layer.area_vectors[i][0], layer.area_vectors[i][1]);
    }
    // At a 90 degree corner the mitre's two neighbours stand l0 / sqrt(2) apart; along an edge of
    // length L the spacing is L / round(L / l0), within l0 / 2 of l0 for L of a few l0.
    EXPECT_LE(widest, 1.5 * l0) << "layer " << k;
    EXPECT_GE(closest, 0.5 * l0) << "layer " << k;
  }
  EXPECT_LT(closure.norm(), 1e-12 * geometry::perimeter(v));
}

TEST(Outline, LayersAlongAWedgeHaveNoGapsNoDoublesAndClose) {
  expect_layers(kWedge, 0.004);
}

TEST(Outline, LayersAlongAConcaveSectionHaveNoGapsNoDoublesAndClose) {
  // An L: five convex corners and one reflex (270 degrees), edges at 20 degrees to the axes.
  Outline l = {{0, 0}, {0.2, 0}, {0.2, 0.06}, {0.06, 0.06}, {0.06, 0.2}, {0, 0.2}};
  const double c = std::cos(0.35), s = std::sin(0.35);
  for (auto& p : l) p = {c * p[0] - s * p[1], s * p[0] + c * p[1]};
  expect_layers(l, 0.005);
}

TEST(Outline, AKeelSharperThanTheLayersDropsTheEdgeThatCollapsesAndStillCloses) {
  // A thin triangle: its short base collapses in the deeper layers.
  const Outline sliver = {{0, 0}, {0.3, 0.0}, {0.3, 0.012}};
  const geometry::Layer wall = geometry::inner_layer(sliver, 0.001, 0.002);
  Eigen::Vector2d closure = Eigen::Vector2d::Zero();
  for (const auto& a : wall.area_vectors) closure += Eigen::Vector2d(a[0], a[1]);
  EXPECT_LT(closure.norm(), 1e-12);
  EXPECT_TRUE(geometry::inner_layer(sliver, 0.02, 0.002).points.empty());  // deeper than the solid
}

// Still water around three obstacles with the corners a section brings: a square turned by 30
// degrees (convex right angles, edges off the lattice), a triangle of 60 degree corners (sharp
// convex) and an L turned by 20 degrees (a reflex corner of 270 degrees, the water in a corner).
// The number density of Eq. 9 of every fluid particle within 1.5 l0 of a solid, whatever the
// corner beside it, lies in [0.65, 1.15] n0 (measured 0.71-0.77 lowest, 0.96-1.09 highest; the
// water's lattice meets the wall layer at angles, so the gap between them is 0.75 l0 to 1.75 l0
// where the tank's is l0; the bound is an exact property of the scene, the same on any thread
// count). Particles below 0.8 n0 start as free surface (Eq. 10) and settle in the first steps.
TEST(OutlineInStillWater, NumberDensityNextToEachKindOfCornerIsNearN0) {
  const double l0 = 0.005;
  auto points = [](Outline v, double angle, double x, double y) {
    std::string text;
    const double c = std::cos(angle), s = std::sin(angle);
    for (const auto& p : v)
      text += "points { x: " + std::to_string(x + c * p[0] - s * p[1]) +
              " y: " + std::to_string(y + s * p[0] + c * p[1]) + " } ";
    return text;
  };
  const Outline square = {{-0.05, -0.05}, {0.05, -0.05}, {0.05, 0.05}, {-0.05, 0.05}};
  const Outline triangle = {{0, 0}, {0.1, 0}, {0.05, 0.05 * std::sqrt(3.0)}};
  const Outline ell = {{0, 0}, {0.12, 0}, {0.12, 0.04}, {0.04, 0.04}, {0.04, 0.12}, {0, 0.12}};
  const std::vector<std::pair<const char*, std::string>> solids = {
      {"square turned 30 degrees", points(square, std::numbers::pi / 6, 0.15, 0.15)},
      {"triangle of 60 degrees", points(triangle, 0.1, 0.35, 0.1)},
      {"L turned 20 degrees", points(ell, 0.35, 0.6, 0.08)}};
  std::string text = R"(name: "corners" end_time: 1e-6 gravity {}
fluid { density: 1000 l0: 0.005 particle_shifting: 0
  tank { lower { x: 0 y: 0 } upper { x: 0.8 y: 0.4 } }
  water { lower { x: 0 y: 0 } upper { x: 0.8 y: 0.32 } }
)";
  for (const auto& [name, p] : solids) text += "  obstacle_outlines { " + p + "}\n";
  text += "}\n";
  const config::Case cfg = parse_case(text, "corners.case");
  mps::Solver solver(cfg, mps::build_scene(cfg, "corners.case"));
  solver.step(1e-7);  // the number density is computed on the positions the scene built
  const mps::Particles& ps = solver.particles();
  for (std::size_t s = 0; s < solids.size(); ++s) {
    const Outline v = outline_of(cfg.fluid().obstacle_outlines(static_cast<int>(s)));
    double lo = 1e9, hi = 0.0;
    int count = 0;
    for (std::size_t i = ps.first_fluid; i < ps.size(); ++i) {
      if (geometry::signed_distance(v, {ps.r[0][i], ps.r[1][i]}) > 1.5 * l0) continue;
      const double ratio = ps.n[i] / solver.model().n0_small;
      lo = std::min(lo, ratio);
      hi = std::max(hi, ratio);
      ++count;
    }
    ASSERT_GT(count, 20) << solids[s].first;
    EXPECT_GT(lo, 0.65) << solids[s].first;
    EXPECT_LT(hi, 1.15) << solids[s].first;
  }
}

}  // namespace
