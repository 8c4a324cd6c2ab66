// structure_fem against beam and ring theory (docs/reference/README.md) and exact
// properties of Newmark's average-acceleration scheme.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "common/case_loader.hpp"
#include "common/error.hpp"
#include "structure_fem/modal.hpp"
#include "structure_fem/newmark.hpp"

namespace {

using namespace mpsfem;
using config::FemStructure;
using Eigen::VectorXd;

constexpr double kE = 2e11, kRho = 7800, kL = 1.0, kT = 0.05, kP = 1000.0;

config::Case cantilever(FemStructure::Element element, int elements, int layers) {
  config::Case c;
  auto* f = c.mutable_structure()->mutable_fem();
  f->set_element(element);
  f->set_plane_model(FemStructure::PLANE_STRESS);
  f->set_youngs_modulus(kE);
  f->set_poisson_ratio(0.3);
  f->set_density(kRho);
  f->set_thickness(kT);
  f->set_elements(elements);
  f->set_layers(layers);
  f->mutable_beam()->mutable_root();
  f->mutable_beam()->set_length(kL);
  f->mutable_beam()->mutable_tip_load()->set_y(-kP);
  return c;
}

double tip_deflection(const fem::Model& model, const VectorXd& u) {
  double dy = 0.0;
  for (int n : model.mesh().tip_nodes)
    dy += u[n * model.mesh().dofs_per_node + 1] / model.mesh().tip_nodes.size();
  return dy;
}

VectorXd tip_load(const fem::Model& model, double py) {
  VectorXd f = VectorXd::Zero(model.mesh().dofs());
  for (int n : model.mesh().tip_nodes)
    f[n * model.mesh().dofs_per_node + 1] = py / model.mesh().tip_nodes.size();
  return f;
}

const double kInertia = kT * kT * kT / 12.0;
const double kTipTheory = -kP * kL * kL * kL / (3.0 * kE * kInertia);

TEST(Cantilever, FrameTipDeflection) {
  const fem::Model model(cantilever(FemStructure::FRAME, 10, 1));
  const double dy = tip_deflection(model, fem::solve_static(model, tip_load(model, -kP)));
  EXPECT_NEAR(dy, kTipTheory, 0.005 * std::fabs(kTipTheory));
}

TEST(Cantilever, PlaneElementTipDeflectionWithFourLayers) {
  const fem::Model model(cantilever(FemStructure::PLANE, 40, 4));
  const double dy = tip_deflection(model, fem::solve_static(model, tip_load(model, -kP)));
  EXPECT_NEAR(dy, kTipTheory, 0.02 * std::fabs(kTipTheory));
}

TEST(Cantilever, FirstBendingFrequency) {
  const fem::Model model(cantilever(FemStructure::FRAME, 20, 1));
  const fem::Modes modes = fem::natural_modes(model, 3);
  const double theory = 1.87510 * 1.87510 / (2 * std::numbers::pi) *
                        std::sqrt(kE * kInertia / (kRho * kT * std::pow(kL, 4)));
  EXPECT_EQ(modes.rigid_body_modes, 0);
  EXPECT_NEAR(modes.frequencies[0], theory, 0.01 * theory);
}

TEST(Cantilever, StaticAnalysisOfAFreeStructureIsRefused) {
  config::Case c = cantilever(FemStructure::FRAME, 10, 1);
  c.mutable_structure()->mutable_fem()->clear_beam();
  c.mutable_structure()->mutable_fem()->mutable_ring();
  c.mutable_body()->mutable_circle()->set_radius(0.055);
  c.mutable_body()->mutable_circle()->mutable_center();
  const fem::Model model(c);
  EXPECT_THROW(fem::solve_static(model, VectorXd::Ones(model.mesh().dofs())), UserError);
}

config::Case shell(FemStructure::Element element, double E) {
  config::Case c;
  auto* f = c.mutable_structure()->mutable_fem();
  f->set_element(element);
  f->set_youngs_modulus(E);
  f->set_poisson_ratio(0.34);
  f->set_density(7000);
  f->set_thickness(0.002);
  f->set_elements(100);
  f->mutable_ring();
  c.mutable_body()->mutable_circle()->set_radius(0.055);
  c.mutable_body()->mutable_circle()->mutable_center();
  return c;
}

// Plane strain (E / (1 - nu^2)) in-plane ring frequencies of the reference table.
struct RingCase {
  FemStructure::Element element;
  double E, n2, n3, n4;
};

class FreeRing : public ::testing::TestWithParam<RingCase> {};

TEST_P(FreeRing, BendingFrequenciesAndThreeZeroModes) {
  const RingCase rc = GetParam();
  const fem::Model model(shell(rc.element, rc.E));
  const fem::Modes modes = fem::natural_modes(model, 9);
  ASSERT_EQ(modes.rigid_body_modes, 3);
  // Each bending mode n comes as a pair (cos and sin n theta).
  const double expected[3] = {rc.n2, rc.n3, rc.n4};
  for (int n = 0; n < 3; ++n)
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(modes.frequencies[3 + 2 * n + k], expected[n], 0.02 * expected[n])
          << "n = " << n + 2;
}

INSTANTIATE_TEST_SUITE_P(BothFamilies, FreeRing,
                         ::testing::Values(RingCase{FemStructure::FRAME, 1e9, 33.98, 96.12, 184.30},
                                           RingCase{FemStructure::PLANE, 1e9, 33.98, 96.12, 184.30},
                                           RingCase{FemStructure::FRAME, 1e8, 10.75, 30.40, 58.28},
                                           RingCase{FemStructure::PLANE, 1e8, 10.75, 30.40, 58.28}),
                         [](const ::testing::TestParamInfo<RingCase>& info) {
                           const RingCase& rc = info.param;
                           return std::string(rc.element == FemStructure::FRAME ? "Frames"
                                                                                : "Plane") +
                                  (rc.E == 1e9 ? "_E1GPa" : "_E0p1GPa");
                         });

// The same ring as plane elements on a mesh Gmsh makes from tests/cases/ring_gmsh.geo (read
// through Gmsh's API): the reference table's frequencies within 2% (measured +0.18, +0.30 and
// +0.49% for n = 2, 3, 4) and the three zero modes; the mesh's wetted outline is its outer face,
// 100 nodes on the circle.
TEST(FreeRing, PlaneElementsOnAGmshMesh) {
  const std::string text = R"(name: "ring_gmsh" end_time: 0.01 gravity {}
structure { solver: "structure_fem"
  fem { element: PLANE youngs_modulus: 1e9 poisson_ratio: 0.34 density: 7000
        gmsh { file: "ring_gmsh.geo" } } }
body { polygon { file: "ring_gmsh.geo" } }
)";
  const config::Case c =
      parse_case(text, std::string(MPSFEM_SOURCE_DIR) + "/tests/cases/ring_gmsh.case");
  const fem::Model model(c);
  EXPECT_EQ(model.mesh().quads.size(), 100u);
  ASSERT_EQ(model.mesh().interface.size(), 100u);
  for (const int n : model.mesh().interface)
    EXPECT_NEAR(std::hypot(model.mesh().x[n], model.mesh().y[n]), 0.055, 1e-12);
  const fem::Modes modes = fem::natural_modes(model, 9);
  ASSERT_EQ(modes.rigid_body_modes, 3);
  const double expected[3] = {33.98, 96.12, 184.30};
  for (int n = 0; n < 3; ++n)
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(modes.frequencies[3 + 2 * n + k], expected[n], 0.02 * expected[n])
          << "n = " << n + 2;
}

TEST(Newmark, UndampedFreeVibrationConservesEnergy) {
  const fem::Model model(cantilever(FemStructure::FRAME, 20, 1));
  fem::Newmark nm(model);
  const double dt = 1e-4;
  for (int i = 0; i < 50; ++i) nm.step(dt, tip_load(model, -kP));
  const VectorXd zero = VectorXd::Zero(model.mesh().dofs());
  nm.step(dt, zero);
  const double e0 = nm.energy();
  ASSERT_GT(e0, 0.0);
  for (int i = 0; i < 1000; ++i) nm.step(dt, zero);
  EXPECT_LT(std::fabs(nm.energy() - e0) / e0, 1e-6);
}

TEST(Newmark, FreeBodyFallsExactlyUnderGravity) {
  config::Case c = shell(FemStructure::FRAME, 1e9);
  c.mutable_gravity()->set_y(-9.81);
  const fem::Model model(c);
  fem::Newmark nm(model);
  const double dt = 2e-4;
  for (int i = 0; i < 500; ++i) nm.step(dt, model.gravity_load());
  const double t = 500 * dt, expected = -0.5 * 9.81 * t * t;
  const VectorXd u = nm.displacement();
  for (int n = 0; n < model.mesh().nodes(); ++n) {
    EXPECT_NEAR(u[3 * n + 1], expected, 1e-9 * std::fabs(expected));
    EXPECT_NEAR(u[3 * n], 0.0, 1e-9 * std::fabs(expected));
  }
}

TEST(Newmark, RayleighDampingGivesTheTargetDecay) {
  config::Case c = cantilever(FemStructure::FRAME, 20, 1);
  const fem::Modes modes = fem::natural_modes(fem::Model(c), 2);
  auto* f = c.mutable_structure()->mutable_fem();
  const double zeta = 0.02;
  f->set_damping_ratio_1(zeta);
  f->set_damping_frequency_1(modes.frequencies[0]);
  f->set_damping_ratio_2(zeta);
  f->set_damping_frequency_2(modes.frequencies[1]);
  const fem::Model model(c);
  // Start from the static deflection (nearly the first mode) and let go.
  fem::Newmark nm(model);
  const double period = 1.0 / modes.frequencies[0], dt = period / 400.0;
  for (int i = 0; i < 4000; ++i) nm.step(dt, tip_load(model, -kP));  // settles by damping
  const VectorXd zero = VectorXd::Zero(model.mesh().dofs());
  std::vector<double> peaks;
  double prev = 0.0, prev2 = 0.0;
  for (int i = 0; i < 4000; ++i) {
    nm.step(dt, zero);
    const double y = -tip_deflection(model, nm.displacement());
    if (i > 2 && prev > prev2 && prev > y && prev > 0) peaks.push_back(prev);
    prev2 = prev;
    prev = y;
  }
  ASSERT_GE(peaks.size(), 6u);
  // Log decrement over five cycles: delta = 2 pi zeta / sqrt(1 - zeta^2).
  const double delta = std::log(peaks[1] / peaks[6]) / 5.0;
  const double measured =
      delta / std::sqrt(4 * std::numbers::pi * std::numbers::pi + delta * delta);
  EXPECT_NEAR(measured, zeta, 0.02 * zeta);
}

// The spectral radius of Newmark's amplification matrix for an undamped oscillator at
// Omega = omega dt (state x, v dt, a dt^2), with beta = (gamma + 1/2)^2 / 4.
double newmark_spectral_radius(double gamma, double omega_dt) {
  const double beta = 0.25 * (gamma + 0.5) * (gamma + 0.5), w2 = omega_dt * omega_dt;
  Eigen::Matrix3d amplification;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d s = Eigen::Vector3d::Unit(i);
    const double a1 = -w2 * (s[0] + s[1] + (0.5 - beta) * s[2]) / (1.0 + beta * w2);
    amplification.col(i) << s[0] + s[1] + (0.5 - beta) * s[2] + beta * a1,
        s[1] + (1.0 - gamma) * s[2] + gamma * a1, a1;
  }
  return amplification.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(Newmark, GammaAboveOneHalfDampsAsTheAmplificationMatrixSays) {
  // The limit of high frequencies: rho = (3/2 - gamma) / (gamma + 1/2), 1 at the paper's 1/2.
  EXPECT_NEAR(newmark_spectral_radius(0.5, 1e4), 1.0, 1e-9);
  EXPECT_NEAR(newmark_spectral_radius(0.6, 1e4), 0.9 / 1.1, 1e-6);
  // The cantilever under a tip load applied at once from rest swings about its static
  // deflection, nearly in its first mode: at 400 steps a period its swing decays by
  // rho(2 pi / 400)^400 a period (0.99508 for gamma = 0.6; the higher modes it carries are
  // damped far faster: gone by the fifth cycle), measured over the seven cycles after it
  // (0.995040 a period against 0.995078: the decrement within 0.8%, asserted within 5%).
  config::Case c = cantilever(FemStructure::FRAME, 20, 1);
  const fem::Modes modes = fem::natural_modes(fem::Model(c), 1);
  c.mutable_structure()->mutable_fem()->set_newmark_gamma(0.6);
  const fem::Model model(c);
  const double period = 1.0 / modes.frequencies[0], dt = period / 400.0;
  const double rest = tip_deflection(model, fem::solve_static(model, tip_load(model, -kP)));
  fem::Newmark nm(model);
  std::vector<double> peaks;
  double prev = 0.0, prev2 = 0.0;
  for (int i = 0; i < 5200; ++i) {
    nm.step(dt, tip_load(model, -kP));
    const double y = rest - tip_deflection(model, nm.displacement());  // swing past the rest
    if (i > 2 && prev > prev2 && prev > y && prev > 0) peaks.push_back(prev);
    prev2 = prev;
    prev = y;
  }
  ASSERT_GE(peaks.size(), 12u);
  const double measured = std::pow(peaks[11] / peaks[4], 1.0 / 7.0);
  const double theory = std::pow(newmark_spectral_radius(0.6, 2 * std::numbers::pi / 400.0), 400);
  EXPECT_NEAR(1.0 - measured, 1.0 - theory, 0.05 * (1.0 - theory)) << measured << " " << theory;
}

TEST(StableStep, MatchesTheDilatationalWaveSpeed) {
  const fem::Model model(shell(FemStructure::FRAME, 1e9));
  const double cs = std::sqrt(1e9 * (1 - 0.34) / (7000 * (1 + 0.34) * (1 - 2 * 0.34)));
  const double edge = 2 * 0.054 * std::sin(std::numbers::pi / 100);
  EXPECT_NEAR(model.stable_dt(), edge / cs, 1e-12);
  EXPECT_NEAR(model.stable_dt(), 7.2e-6, 0.3e-6);  // the issue's "about 7e-6 s"
}

}  // namespace

namespace {

using namespace mpsfem;
using config::FemStructure;

config::Case corotational_cantilever() {
  config::Case c;
  auto* f = c.mutable_structure()->mutable_fem();
  f->set_element(FemStructure::FRAME);
  f->set_plane_model(FemStructure::PLANE_STRESS);
  f->set_youngs_modulus(2e11);
  f->set_density(7800);
  f->set_thickness(0.05);
  f->set_elements(20);
  f->set_corotational(true);
  f->set_load_steps(30);
  f->mutable_beam()->mutable_root();
  f->mutable_beam()->set_length(1.0);
  return c;
}

TEST(Corotational, RigidRotationByNinetyDegreesHasNoStrain) {
  const fem::Model model(corotational_cantilever());
  const auto& m = model.mesh();
  Eigen::VectorXd y(m.dofs());
  for (int n = 0; n < m.nodes(); ++n) {  // rotate every node by +90 degrees about the root
    y[3 * n] = -m.y[n] - m.x[n];
    y[3 * n + 1] = m.x[n] - m.y[n];
    y[3 * n + 2] = std::numbers::pi / 2;
  }
  Eigen::VectorXd f;
  model.internal_force(y, f, nullptr);
  EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-6);  // N, against element forces of order EA = 1e10
}

// Bisshopp & Drucker's elastica for a cantilever under a dead tip load, P L^2 / (E I) = alpha:
// vertical and horizontal tip displacements over L (checked by a shooting solution).
struct Elastica {
  double alpha, vertical, horizontal;
};

class LargeDeflection : public ::testing::TestWithParam<Elastica> {};

TEST_P(LargeDeflection, MatchesTheElastica) {
  const Elastica e = GetParam();
  const fem::Model model(corotational_cantilever());
  const double EI = 2e11 * std::pow(0.05, 3) / 12.0, P = e.alpha * EI;  // L = 1
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.mesh().dofs());
  const int tip = model.mesh().tip_nodes[0];
  load[3 * tip + 1] = -P;
  const Eigen::VectorXd y = fem::solve_static(model, load);
  EXPECT_NEAR(-y[3 * tip + 1], e.vertical, 0.02 * e.vertical);
  EXPECT_NEAR(-y[3 * tip], e.horizontal, 0.02 * e.horizontal);
  // The same beam in the linear model: alpha / 3 and no shortening, visibly off the elastica
  // (by 10% and 80% at alpha = 1 and 3), which is what the co-rotational frames are for.
  config::Case linear = corotational_cantilever();
  linear.mutable_structure()->mutable_fem()->set_corotational(false);
  const fem::Model lin(linear);
  const Eigen::VectorXd z = fem::solve_static(lin, load);
  EXPECT_NEAR(-z[3 * tip + 1], e.alpha / 3.0, 1e-3 * e.alpha / 3.0);
  EXPECT_NEAR(z[3 * tip], 0.0, 1e-12);
  EXPECT_GT(-z[3 * tip + 1] - e.vertical, 0.05 * e.vertical);
}

INSTANTIATE_TEST_SUITE_P(BisshoppDrucker, LargeDeflection,
                         ::testing::Values(Elastica{1.0, 0.30172, 0.05643},
                                           Elastica{3.0, 0.60325, 0.25442}),
                         [](const ::testing::TestParamInfo<Elastica>& info) {
                           return "PL2_over_EI_" +
                                  std::to_string(static_cast<int>(info.param.alpha));
                         });

TEST(Corotational, SmallVibrationMatchesTheLinearModel) {
  config::Case c = corotational_cantilever();
  const fem::Model nonlinear(c);
  c.mutable_structure()->mutable_fem()->set_corotational(false);
  const fem::Model linear(c);
  fem::Newmark a(nonlinear), b(linear);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(linear.mesh().dofs());
  load[3 * linear.mesh().tip_nodes[0] + 1] = -10.0;  // tip deflection ~1e-5 L
  for (int i = 0; i < 200; ++i) {
    a.step(1e-4, load);
    b.step(1e-4, load);
  }
  const int tip = 3 * linear.mesh().tip_nodes[0] + 1;
  EXPECT_NEAR(a.displacement()[tip], b.displacement()[tip],
              1e-3 * std::fabs(b.displacement()[tip]));
}

}  // namespace

namespace {

TEST(ElementResults, FrameMomentIsTheStaticMomentOfTheTipLoad) {
  using namespace mpsfem;
  const fem::Model model(cantilever(config::FemStructure::FRAME, 10, 1));
  const Eigen::VectorXd u = fem::solve_static(model, tip_load(model, -kP));
  std::vector<double> axial, moment;
  model.element_results(u, axial, moment);
  ASSERT_EQ(moment.size(), 10u);
  for (int e = 0; e < 10; ++e) {
    const double arm = kL - (e + 0.5) * kL / 10;  // to the element's mid-span
    EXPECT_NEAR(std::fabs(moment[e]), kP * arm, 1e-6 * kP * kL) << "element " << e;
    EXPECT_NEAR(axial[e], 0.0, 1e-6 * kP);
  }
}

TEST(ElementResults, PlaneElementStressFollowsBeamTheory) {
  using namespace mpsfem;
  const fem::Model model(cantilever(config::FemStructure::PLANE, 40, 4));
  const Eigen::VectorXd u = fem::solve_static(model, tip_load(model, -kP));
  std::vector<double> vm, unused;
  model.element_results(u, vm, unused);
  // The outermost layer's centre sits 3t/8 from the axis: sigma = M y / I in the middle of the
  // beam.
  const int e = 20 * 4 + 3;  // element 20 along, top layer
  const double M = kP * (kL - 20.5 * kL / 40), sigma = M * (3 * kT / 8) / kInertia;
  EXPECT_NEAR(vm[e], sigma, 0.03 * sigma);
}

}  // namespace

namespace {

// Frame displacements of a rigid turn by `a` about the origin (the beam's root).
Eigen::VectorXd rigid_turn(const fem::Mesh& m, double a) {
  Eigen::VectorXd y(m.dofs());
  for (int n = 0; n < m.nodes(); ++n) {
    y[3 * n] = std::cos(a) * m.x[n] - std::sin(a) * m.y[n] - m.x[n];
    y[3 * n + 1] = std::sin(a) * m.x[n] + std::cos(a) * m.y[n] - m.y[n];
    y[3 * n + 2] = a;
  }
  return y;
}

// The wetted surface of a co-rotational beam: its points ride on the nodes at the face offset,
// so a rigid turn of the whole beam moves every point as the rigid turn of its position.
TEST(BeamSurface, RigidTurnMovesEveryPointRigidly) {
  const fem::Model model(corotational_cantilever());
  const auto& m = model.mesh();
  const double a = 1.0;  // rad
  const double c = std::cos(a), s = std::sin(a);
  const Eigen::VectorXd y = rigid_turn(m, a), v = Eigen::VectorXd::Zero(m.dofs());
  const std::size_t points = m.interface.size();
  std::vector<double> d(2 * points), u(2 * points);
  model.interface_motion(y, v, d, u);
  for (std::size_t p = 0; p < points; ++p) {
    const double x0 = m.x[m.interface[p]] + m.interface_offsets[2 * p];
    const double y0 = m.y[m.interface[p]] + m.interface_offsets[2 * p + 1];
    EXPECT_NEAR(d[2 * p], c * x0 - s * y0 - x0, 1e-12) << "point " << p;
    EXPECT_NEAR(d[2 * p + 1], s * x0 + c * y0 - y0, 1e-12) << "point " << p;
  }
}

// A uniform pressure on the wetted chain (both faces and the free end, the clamped end left
// out) pushes the beam toward its root with p t: the closed contour's integral of n is zero, and
// the clamped end is what is missing. It turns with the beam in the co-rotational model.
TEST(BeamSurface, UniformPressurePushesTowardTheRootAndTurnsWithTheBeam) {
  const fem::Model model(corotational_cantilever());
  const auto& m = model.mesh();
  const double p = 1000.0, t = m.thickness;
  const std::vector<double> pressure(m.interface.size(), p);
  for (const double a : {0.0, 0.7}) {
    const Eigen::VectorXd y = rigid_turn(m, a);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(m.dofs());
    model.add_pressure_load(pressure, y, f);
    double fx = 0.0, fy = 0.0;
    for (int n = 0; n < m.nodes(); ++n) {
      fx += f[3 * n];
      fy += f[3 * n + 1];
    }
    EXPECT_NEAR(fx, -p * t * std::cos(a), 1e-9) << "turned by " << a;
    EXPECT_NEAR(fy, -p * t * std::sin(a), 1e-9) << "turned by " << a;
  }
}

// The linear model takes its loads on the reference configuration, moments included: a uniform
// pressure on a bent linear beam loads its nodes exactly as on the straight one (had the face
// offsets turned with the nodes, the faces' p t per unit length would add a moment theta p t, a
// compression the linear frame's free end does not balance).
TEST(BeamSurface, LinearModelTakesLoadsOnTheReferenceConfiguration) {
  config::Case c = corotational_cantilever();
  c.mutable_structure()->mutable_fem()->set_corotational(false);
  const fem::Model model(c);
  const auto& m = model.mesh();
  const std::vector<double> pressure(m.interface.size(), 1000.0);
  Eigen::VectorXd bent = Eigen::VectorXd::Zero(m.dofs());
  for (int n = 0; n < m.nodes(); ++n) {  // a bending shape with rotations up to 0.1 rad
    const double s = m.x[n];
    bent[3 * n + 1] = 0.05 * s * s;
    bent[3 * n + 2] = 0.1 * s;
  }
  Eigen::VectorXd straight = Eigen::VectorXd::Zero(m.dofs()), turned = straight;
  model.add_pressure_load(pressure, Eigen::VectorXd::Zero(m.dofs()), straight);
  model.add_pressure_load(pressure, bent, turned);
  EXPECT_LT((turned - straight).cwiseAbs().maxCoeff(), 1e-12 * straight.cwiseAbs().maxCoeff());
}

}  // namespace

namespace {

// The implicit coupling's rollback: a step repeated from the kept state under the same load
// gives the same bits, whatever was tried in between (a co-rotational beam, several substeps).
TEST(Newmark, StepRepeatedFromTheKeptStateGivesTheSameBits) {
  const mpsfem::fem::Model model(corotational_cantilever());
  mpsfem::fem::Newmark nm(model);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(model.mesh().dofs());
  const int tip = 3 * model.mesh().tip_nodes[0] + 1;
  load[tip] = -2e5;  // a large deflection: the Newton iterations of the co-rotational frames
  for (int i = 0; i < 5; ++i) nm.step(1e-3, load);
  mpsfem::fem::Newmark::State start;
  nm.keep(start);
  auto advance = [&](double f) {
    load[tip] = f;
    for (int s = 0; s < 3; ++s) nm.step(1e-3 / 3, load);
    return std::vector<double>(nm.displacement().begin(), nm.displacement().end());
  };
  const std::vector<double> first = advance(-3e5);
  const std::vector<double> velocity(nm.velocity().begin(), nm.velocity().end());
  nm.restore(start);
  advance(-1e5);  // another load tried in between
  nm.restore(start);
  const std::vector<double> again = advance(-3e5);
  ASSERT_EQ(first.size(), again.size());
  EXPECT_EQ(std::memcmp(first.data(), again.data(), first.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(velocity.data(), nm.velocity().data(), velocity.size() * sizeof(double)),
            0);
  EXPECT_GT(std::fabs(first[tip]), 1e-3);  // the beam did move
}

}  // namespace
