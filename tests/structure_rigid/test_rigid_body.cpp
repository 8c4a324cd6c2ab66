// The rigid body alone: Newmark (Eqs. 14-15) is exact for constant acceleration, and a uniform
// pressure has no resultant; a forced body ignores its load.
#include <gtest/gtest.h>

#include "structure_rigid/rigid_body.hpp"

namespace {

mpsfem::config::Case free_body() {
  mpsfem::config::Case c;
  c.mutable_gravity()->set_y(-9.81);
  auto* r = c.mutable_structure()->mutable_rigid();
  r->set_mass(4.752);
  r->set_moment_of_inertia(0.01);
  r->set_surface_nodes(64);
  c.mutable_body()->mutable_circle()->set_radius(0.055);
  c.mutable_body()->mutable_circle()->mutable_center()->set_y(1.0);
  c.mutable_body()->mutable_initial_velocity()->set_y(-2.955);
  return c;
}

TEST(RigidBody, FreeFallIsExact) {
  mpsfem::rigid::RigidBody body(free_body());
  const double dt = 1e-3;
  for (int i = 0; i < 300; ++i) body.step(dt, Eigen::Vector3d::Zero());
  const double t = 0.3;
  EXPECT_NEAR(body.q().y(), 1.0 - 2.955 * t - 0.5 * 9.81 * t * t, 1e-12);
  EXPECT_NEAR(body.v().y(), -2.955 - 9.81 * t, 1e-12);
}

TEST(RigidBody, UniformPressureHasNoResultant) {
  mpsfem::rigid::RigidBody body(free_body());
  mpsfem::wire::InterfaceLoad load;
  for (int i = 0; i < body.nodes(); ++i) load.add_pressure(1234.0);
  const Eigen::Vector3d f = body.resultant(load);
  EXPECT_NEAR(f.x(), 0.0, 1e-10);
  EXPECT_NEAR(f.y(), 0.0, 1e-10);
  EXPECT_NEAR(f.z(), 0.0, 1e-12);
}

TEST(RigidBody, FixedDegreesOfFreedomStayPut) {
  auto c = free_body();
  c.mutable_structure()->mutable_rigid()->set_fix_y(true);
  mpsfem::rigid::RigidBody body(c);
  body.step(1e-3, Eigen::Vector3d(0.0, 100.0, 1.0));
  EXPECT_EQ(body.q().y(), 1.0);
  EXPECT_GT(body.q().z(), 0.0);
}

TEST(RigidBody, ForcedMotionKeepsItsVelocityUnderLoad) {
  auto c = free_body();
  c.mutable_structure()->mutable_rigid()->set_forced_motion(true);
  mpsfem::rigid::RigidBody body(c);
  for (int i = 0; i < 100; ++i) body.step(1e-3, Eigen::Vector3d(10.0, 3000.0, 1.0));
  EXPECT_NEAR(body.q().y(), 1.0 - 2.955 * 0.1, 1e-12);
  EXPECT_EQ(body.v().y(), -2.955);
  EXPECT_EQ(body.q().x(), 0.0);
  EXPECT_EQ(body.q().z(), 0.0);
}

}  // namespace
