// The fluid solver's guards around a coupled body: a body pushed out of the tank, or fluid that
// ends up inside the body, stops the run with a line naming the particle; and where the body's
// prescribed motion puts it.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "tests/fluid_mps/run_fluid.hpp"

namespace {

using namespace mpsfem;

std::string error_after_moving_body(double dy) {
  const std::string file = mpsfem::testing::case_path("water_entry_rigid_half_buoyant_coarse");
  const config::Case cfg = load_case(file);
  mps::Solver s(cfg, mps::build_scene(cfg, file));
  const std::size_t n = s.scene().interface_count;
  std::vector<double> displacement(2 * n), velocity(2 * n, 0.0);
  for (std::size_t k = 0; k < n; ++k) displacement[2 * k + 1] = dy;
  s.set_body_motion(displacement, velocity, 0.0);
  try {
    s.step(1e-4);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(BodyGuards, BodyBelowTheFloorStopsTheRun) {
  const std::string e = error_after_moving_body(-0.5);  // centre 0.363 m -> below the floor at 0
  EXPECT_NE(e.find("body particle"), std::string::npos) << e;
  EXPECT_NE(e.find("the body left the tank"), std::string::npos) << e;
}

TEST(BodyGuards, FluidInsideTheBodyStopsTheRun) {
  const std::string e = error_after_moving_body(-0.15);  // the body jumps 0.15 m into the water
  EXPECT_NE(e.find("got inside the body"), std::string::npos) << e;
}

TEST(BodyGuards, BodyAtItsStartPositionIsFine) {
  EXPECT_EQ(error_after_moving_body(0.0), "");
}

// A state given at the step's end (the implicit scheme's, lead = dt) and one given at its start
// (the explicit scheme's, lead 0) that describe the same motion put the body at the same place
// when the step ends: start + dt v. Exact but for the rounding of d + dt v - dt v.
TEST(BodyMotion, StateAtTheStepsEndIsReachedAtTheStepsEnd) {
  const std::string file = mpsfem::testing::case_path("water_entry_rigid_half_buoyant_coarse");
  const config::Case cfg = load_case(file);
  const double dt = 1e-4, vy = -2.955;
  std::vector<std::vector<double>> ends;
  for (const double lead : {0.0, dt}) {
    mps::Solver s(cfg, mps::build_scene(cfg, file));
    const std::size_t n = s.scene().interface_count;
    std::vector<double> d(2 * n, 0.0), v(2 * n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      v[2 * k + 1] = vy;
      d[2 * k + 1] = lead * vy;  // the displacement at the start plus lead v
    }
    s.set_body_motion(d, v, lead);
    s.step(dt);
    const auto& ps = s.particles();
    ends.emplace_back(ps.r[1].begin() + ps.first_body, ps.r[1].begin() + ps.first_fluid);
  }
  ASSERT_EQ(ends[0].size(), ends[1].size());
  for (std::size_t i = 0; i < ends[0].size(); ++i)
    EXPECT_NEAR(ends[1][i], ends[0][i], 1e-15) << "body particle " << i;
}

}  // namespace

namespace {

// The gate as the fluid builds it: its ghosts follow the two face particles of their row, which
// is exact for a rigid turn of the plate.
TEST(PlateBody, GhostsFollowARigidTurnExactly) {
  const std::string file = mpsfem::testing::case_path("elastic_gate_coarse");
  const config::Case cfg = load_case(file);
  mps::Solver s(cfg, mps::build_scene(cfg, file));
  const auto& ps = s.particles();
  const std::size_t walls = s.scene().interface_count;
  ASSERT_GT(ps.body_count(), walls);  // ghosts inside the plate
  const double a = 0.6, c = std::cos(a), sn = std::sin(a);
  const double rx = cfg.body().plate().root().x(), ry = cfg.body().plate().root().y();
  std::vector<double> x0(ps.r[0].begin(), ps.r[0].end()), y0(ps.r[1].begin(), ps.r[1].end());
  auto turned = [&](std::size_t i) {
    const double dx = x0[i] - rx, dy = y0[i] - ry;
    return std::array<double, 2>{rx + c * dx - sn * dy, ry + sn * dx + c * dy};
  };
  std::vector<double> displacement(2 * walls), velocity(2 * walls, 0.0);
  for (std::size_t k = 0; k < walls; ++k) {
    const auto p = turned(ps.first_body + k);
    displacement[2 * k] = p[0] - x0[ps.first_body + k];
    displacement[2 * k + 1] = p[1] - y0[ps.first_body + k];
  }
  s.set_body_motion(displacement, velocity, 0.0);
  for (std::size_t i = ps.first_body; i < ps.first_fluid; ++i) {
    const auto p = turned(i);
    EXPECT_NEAR(ps.r[0][i], p[0], 1e-12) << "body particle " << i;
    EXPECT_NEAR(ps.r[1][i], p[1], 1e-12) << "body particle " << i;
  }
}

// Spray flying at the tank's left wall, aimed between two of its wall particles (l0 apart, so
// a particle on the line between them is l0 / 2 from both, just out of the collision's reach):
// the wall is impermeable all the same. Exact property: the particle never passes the wall's
// face (the tank's edge, x = 0), and it comes back with a velocity pointing into the tank, at
// most the restitution's share of its approach (0.2 of 8 m/s).
TEST(TankWalls, SprayAimedBetweenTwoWallParticlesBouncesOff) {
  const config::Case cfg = parse_case(R"(
    name: "spray_at_a_wall" end_time: 0.01 gravity { y: 0 }
    fluid {
      density: 1000 kinematic_viscosity: 1e-6 l0: 0.01 max_velocity: 100
      tank { lower { x: 0 y: 0 } upper { x: 0.3 y: 0.3 } }
      water { lower { x: 0.1 y: 0.1 } upper { x: 0.11 y: 0.11 } }
    })",
                                      "spray_at_a_wall");
  mps::Scene scene = mps::build_scene(cfg, "spray_at_a_wall");
  mps::Particles& ps = scene.particles;
  ASSERT_EQ(ps.size() - ps.first_fluid, 1u);
  const std::size_t drop = ps.first_fluid;
  // The midpoint between the left wall's particles at the drop's height.
  double below = -1.0;
  for (std::size_t i = 0; i < ps.first_fluid; ++i)
    if (ps.kind[i] == mps::Kind::Wall && ps.r[0][i] < 0.0 && ps.r[1][i] < 0.15)
      below = std::max(below, ps.r[1][i]);
  ASSERT_GT(below, 0.0);
  ps.r[0][drop] = 0.02;
  ps.r[1][drop] = below + 0.5 * cfg.fluid().l0();
  ps.u[0][drop] = -8.0;
  mps::Solver s(cfg, std::move(scene));
  double nearest = 1.0;
  for (int k = 0; k < 100; ++k) {
    s.step(2.5e-4);  // 0.2 l0 a step at 8 m/s
    nearest = std::min(nearest, s.particles().r[0][s.particles().first_fluid]);
  }
  EXPECT_GE(nearest, 0.0);
  const double u = s.particles().u[0][s.particles().first_fluid];
  EXPECT_GT(u, 0.0);
  EXPECT_LE(u, 0.2 * 8.0 + 1e-12);
}

}  // namespace
