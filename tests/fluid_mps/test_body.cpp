// The fluid solver's guards around a coupled body: a body pushed out of the tank, or fluid that
// ends up inside the body, stops the run with a line naming the particle.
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
  s.set_body_motion(displacement, velocity);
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

}  // namespace
