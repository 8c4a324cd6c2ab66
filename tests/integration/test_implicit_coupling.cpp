// The implicit coupling scheme end to end, on the added-mass stand-in (an unbounded ideal fluid
// around a light submerged cylinder, tests/cases/standin_added_mass.case): the staggered scheme
// diverges, the implicit one converges to the exact motion in few iterations a step.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "tests/support/coupled_run.hpp"
#include "tests/support/csv.hpp"

namespace {

using mpsfem::testing::CoupledRun;

// From the case: water density, the cylinder's radius and mass (per unit depth), gravity.
constexpr double kRho = 1000.0, kR = 0.055, kMass = 1.9007, kG = 9.81;
const double kAddedMass = kRho * std::numbers::pi * kR * kR;  // 5.0 x kMass
// (m + m_a) a = (rho pi R^2 - m) g
const double kExact = kG * (kAddedMass - kMass) / (kAddedMass + kMass);

// The folder of this process's case variants, removed when the process exits.
const std::string& variant_dir() {
  static const struct Dir {
    std::string path = ::testing::TempDir() + "/implicit_cases_" + std::to_string(::getpid());
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } dir;
  return dir.path;
}

// The case with each {from, to} replacement made, written into variant_dir().
std::string variant(const std::string& tag,
                    const std::vector<std::pair<std::string, std::string>>& changes) {
  std::ifstream in(std::string(MPSFEM_SOURCE_DIR) + "/tests/cases/standin_added_mass.case");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  for (const auto& [from, to] : changes) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
  }
  const std::string path = variant_dir() + "/" + tag + ".case";
  std::ofstream(path) << s;
  return path;
}

CoupledRun launch(const std::string& case_file, const std::string& tag) {
  return mpsfem::testing::launch(case_file, "added_mass_fluid", "structure_rigid", tag);
}

// The run reached end_time with the exact motion: velocity and rise of constant acceleration.
// Tolerance 1e-6 relative (measured: 4e-13 for IQN-ILS and Aitken at tolerance 1e-9).
void expect_exact_motion(const CoupledRun& r) {
  const auto s = mpsfem::testing::read_csv(r.out + "/structure_series.csv");
  const double t = s.at("t").back();
  ASSERT_NEAR(t, 0.05, 1e-12);
  EXPECT_NEAR(s.at("vy").back(), kExact * t, 1e-6 * kExact * t);
  EXPECT_NEAR(s.at("y").back() - s.at("y").front(), 0.5 * kExact * t * t,
              1e-6 * 0.5 * kExact * t * t);
}

unsigned most_iterations(const CoupledRun& r) {
  const auto c = mpsfem::testing::read_csv(r.out + "/coupler_series.csv");
  double most = 0.0;
  for (double k : c.at("iterations")) most = std::max(most, k);
  EXPECT_EQ(c.at("iterations").size(), 100u);  // every step recorded
  return static_cast<unsigned>(most);
}

void expect_success(CoupledRun& r) {
  EXPECT_EQ(r.coupler->wait(60), 0) << r.coupler->log();
  EXPECT_EQ(r.structure->wait(5), 0) << r.structure->log();
  EXPECT_EQ(r.fluid->wait(5), 0) << r.fluid->log();
}

TEST(ImplicitCoupling, StaggeredSchemeDivergesOnFiveTimesItsMassAdded) {
  CoupledRun r =
      launch(variant("explicit", {{"scheme: IMPLICIT", "scheme: EXPLICIT"}}), "am_explicit");
  EXPECT_EQ(r.coupler->wait(60), 1) << r.coupler->log();
  EXPECT_EQ(r.structure->wait(5), 1);
  EXPECT_EQ(r.fluid->wait(5), 1);
  EXPECT_NE(r.fluid->log().find("runaway limit"), std::string::npos) << r.fluid->log();
  // The velocity's step-to-step change grows by the lag's factor m_a / m = 5, changing sign.
  const auto vy = mpsfem::testing::read_csv(r.out + "/structure_series.csv").at("vy");
  ASSERT_GE(vy.size(), 5u);
  for (std::size_t k = vy.size() - 2; k + 1 < vy.size(); ++k) {
    const double before = vy[k] - vy[k - 1], after = vy[k + 1] - vy[k];
    EXPECT_LT(after / before, -4.0) << "step " << k;
  }
}

TEST(ImplicitCoupling, IqnIlsReachesTheExactMotionInAtMostFiveIterations) {
  CoupledRun r = launch(variant("iqn", {}), "am_iqn");
  expect_success(r);
  expect_exact_motion(r);
  EXPECT_LE(most_iterations(r), 5u);
}

TEST(ImplicitCoupling, AitkenReachesTheExactMotionInAtMostTenIterations) {
  CoupledRun r =
      launch(variant("aitken", {{"acceleration: IQN_ILS", "acceleration: AITKEN"}}), "am_aitken");
  expect_success(r);
  expect_exact_motion(r);
  EXPECT_LE(most_iterations(r), 10u);
}

// Constant relaxation w converges by |1 - 6 w| an iteration here: 0.1 needs 26 iterations for
// 1e-9, so a limit of 5 stops the run with a clear error at the first step.
TEST(ImplicitCoupling, StepBeyondItsIterationLimitStopsTheRunWhenAsked) {
  CoupledRun r = launch(variant("limit", {{"acceleration: IQN_ILS", "acceleration: CONSTANT"},
                                          {"max_iterations: 20", "max_iterations: 5"}}),
                        "am_limit");
  EXPECT_EQ(r.coupler->wait(60), 1);
  EXPECT_EQ(r.structure->wait(5), 1);
  EXPECT_EQ(r.fluid->wait(5), 1);
  EXPECT_NE(r.coupler->log().find("coupling step 0 (t = 0 s) did not converge in 5 iterations"),
            std::string::npos)
      << r.coupler->log();
  EXPECT_NE(r.fluid->log().find("did not converge"), std::string::npos) << r.fluid->log();
}

TEST(ImplicitCoupling, StepBeyondItsIterationLimitGoesOnAndIsCountedWhenAsked) {
  CoupledRun r = launch(variant("go_on", {{"acceleration: IQN_ILS", "acceleration: CONSTANT"},
                                          {"max_iterations: 20", "max_iterations: 5"},
                                          {"at_limit: STOP", "at_limit: CONTINUE"}}),
                        "am_go_on");
  expect_success(r);
  const auto c = mpsfem::testing::read_csv(r.out + "/coupler_series.csv");
  EXPECT_EQ(c.at("iterations").front(), 5.0);
  EXPECT_GT(c.at("residual").front(), 1e-9);  // recorded as it was
  EXPECT_NE(r.coupler->log().find("going on"), std::string::npos) << r.coupler->log();
}

}  // namespace
