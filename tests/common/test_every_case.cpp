// Every case file the project ships (cases/ and tests/cases/) loads and builds its scene, with
// no time step taken: the fluid's water holds its volume in particles, the structure its mass,
// and the rigid body's interface partitions its circle. A case that no longer loads, or whose
// scene no longer matches its own numbers, fails here in a second instead of in a long run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "common/case_loader.hpp"
#include "common/shapes.hpp"
#include "fluid_mps/scene.hpp"
#include "structure_fem/model.hpp"
#include "structure_rigid/rigid_body.hpp"

namespace {

using namespace mpsfem;

std::vector<std::string> every_case() {
  std::vector<std::string> files;
  for (const char* dir : {"/cases", "/tests/cases", "/examples/hull_section"})
    for (const auto& e : std::filesystem::directory_iterator(std::string(MPSFEM_SOURCE_DIR) + dir))
      if (e.path().extension() == ".case") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Water on an l0 lattice: each particle stands for l0^2 of it. Blocks are rounded to whole
// particles, so the volume holds within half a row of particles around each block (measured:
// 0 to 0.21 of a row over the shipped cases).
void expect_water_volume(const config::Case& cfg, const mps::Scene& scene) {
  const config::Fluid& f = cfg.fluid();
  double area = 0.0, perimeter = 0.0;
  for (const auto& w : f.water()) {
    const double a = w.upper().x() - w.lower().x(), b = w.upper().y() - w.lower().y();
    area += a * b;
    perimeter += 2.0 * (a + b);
  }
  const double l0 = f.l0();
  const double volume =
      static_cast<double>(scene.particles.size() - scene.particles.first_fluid) * l0 * l0;
  EXPECT_NEAR(volume, area, 0.5 * perimeter * l0) << "water area " << area;
  // Fluid particles start inside the tank, the body's particles are the coupling interface.
  const auto& ps = scene.particles;
  std::size_t outside = 0;
  for (std::size_t i = ps.first_fluid; i < ps.size(); ++i)
    outside += ps.r[0][i] < f.tank().lower().x() || ps.r[0][i] > f.tank().upper().x() ||
               ps.r[1][i] < f.tank().lower().y();
  EXPECT_EQ(outside, 0u);
  if (cfg.has_body()) {
    EXPECT_GT(scene.interface_count, 0u);
  }
  // The estimate that refuses a scene too large for memory before building it.
  const double built = static_cast<double>(ps.size());
  EXPECT_NEAR(mps::estimated_particles(cfg), built, 0.1 * built);
}

// u^T M u for a unit translation is the structure's mass per unit depth: rho t times the ring's
// mid-line (a polygon of `elements` sides), the beam's length or the strip's mid-line, or rho
// times a Gmsh mesh's area.
void expect_structure_mass(const config::Case& cfg) {
  const fem::Model model(cfg);
  const fem::Mesh& mesh = model.mesh();
  Eigen::VectorXd ux = Eigen::VectorXd::Zero(mesh.dofs());
  for (int n = 0; n < mesh.nodes(); ++n) ux[mesh.dofs_per_node * n] = 1.0;
  const double mass = ux.dot(model.mass() * ux);
  const auto& fem = cfg.structure().fem();
  double expected = 0.0;
  if (fem.has_ring()) {
    const double t = fem.thickness(), mid = cfg.body().circle().radius() - 0.5 * t;
    const int n = fem.elements();
    expected = fem.density() * t * 2.0 * n * mid * std::sin(std::numbers::pi / n);
  } else if (fem.has_gmsh()) {  // rho times the mesh's area
    for (const auto& q : mesh.quads)
      for (int c = 0; c < 4; ++c)
        expected += 0.5 * fem.density() *
                    (mesh.x[q[c]] * mesh.y[q[(c + 1) % 4]] - mesh.x[q[(c + 1) % 4]] * mesh.y[q[c]]);
  } else if (fem.has_strip()) {  // rho t times the mid-line's length
    const auto& strip = cfg.body().strip();
    for (int i = 0; i + 1 < strip.points_size(); ++i)
      expected += fem.density() * strip.thickness() *
                  std::hypot(strip.points(i + 1).x() - strip.points(i).x(),
                             strip.points(i + 1).y() - strip.points(i).y());
  } else {
    const bool plate = cfg.has_body() && cfg.body().has_plate();
    const double t = plate ? cfg.body().plate().thickness() : fem.thickness();
    const double length = plate ? cfg.body().plate().length() : fem.beam().length();
    expected = fem.density() * t * length;
  }
  EXPECT_NEAR(mass, expected, 1e-3 * expected);
  EXPECT_GT(model.stable_dt(), 0.0);
}

// The rigid body's interface points cover its outline (a circle's evenly, a polygon's as the
// fluid's wall layer): their lengths add up to the outline's (a polygon's corner point carries
// the resultant of its two half-stretches, shorter than their sum by under l0 a corner), and a
// uniform pressure has no resultant.
void expect_rigid_interface(const config::Case& cfg) {
  const rigid::RigidBody body(cfg);
  if (cfg.body().has_circle()) {
    EXPECT_EQ(body.nodes(), cfg.structure().rigid().surface_nodes());
  }
  double length = 0.0, fx = 0.0, fy = 0.0;
  for (int i = 0; i < body.nodes(); ++i) {
    length += body.areas()[i];
    fx += body.areas()[i] * body.reference_normals()[2 * i];
    fy += body.areas()[i] * body.reference_normals()[2 * i + 1];
  }
  const double outline = wetted_length(cfg.body());
  if (cfg.body().has_circle()) {
    EXPECT_NEAR(length, outline, 1e-12 * outline);
  } else {
    EXPECT_NEAR(length, outline, cfg.body().polygon().points_size() * cfg.fluid().l0());
  }
  EXPECT_NEAR(std::hypot(fx, fy), 0.0, 1e-9 * outline);
}

class EveryCase : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryCase, LoadsAndBuildsItsScene) {
  const std::string file = GetParam();
  const config::Case cfg = load_case(file);
  EXPECT_GT(cfg.end_time(), 0.0);
  if (cfg.has_fluid() && cfg.fluid().solver() == "fluid_mps")
    expect_water_volume(cfg, mps::build_scene(cfg, file));
  if (cfg.has_structure() && cfg.structure().solver() == "structure_fem")
    expect_structure_mass(cfg);
  if (cfg.has_structure() && cfg.structure().solver() == "structure_rigid")
    expect_rigid_interface(cfg);
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryCase, ::testing::ValuesIn(every_case()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           const std::filesystem::path p(info.param);
                           std::string name =
                               p.parent_path().filename().string() + "_" + p.stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
