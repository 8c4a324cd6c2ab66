// The executables as a user runs them: a bad case file, structure_fem's standalone analyses, a
// coupled run over tcp, the connect timeout, a solver failure relayed to the other solver, and
// the coupler's alternative step rule and force transfer on the exact hydrostatic stand-in.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include "coupler/transport/link.hpp"
#include "tests/support/coupled_run.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/process.hpp"

namespace {

using mpsfem::testing::Process;
using mpsfem::testing::read_csv;

const std::string kBin = MPSFEM_BIN_DIR;
const std::string kCases = std::string(MPSFEM_SOURCE_DIR) + "/tests/cases/";
constexpr double kRho = 1000.0, kG = 9.81, kR = 0.055;

// A private folder for the test, removed when it passes.
class Executables : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/executables_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) std::filesystem::remove_all(dir_, ignored);
  }
  // A copy of tests/cases/NAME.case with `from` replaced by `to`, in the test's folder.
  std::string edited(const std::string& name, const std::string& from, const std::string& to) {
    std::ifstream in(kCases + name + ".case");
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from << " not in " << name;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const std::string path = dir_ + "/" + name + "_edited.case";
    std::ofstream(path) << text;
    return path;
  }
  std::unique_ptr<Process> start(const std::string& exe, std::vector<std::string> args,
                                 const std::string& log) {
    args.insert(args.begin(), kBin + "/" + exe);
    return std::make_unique<Process>(std::move(args), dir_ + "/" + log);
  }
  std::string dir_;
};

TEST_F(Executables, EveryExecutableRefusesABadCaseWithOneLineNamingFileLineAndField) {
  const std::string bad = edited("standin_held", "density: 1000", "density: -1000");
  for (const std::string exe : {"coupler", "fluid_mps", "structure_fem", "structure_rigid"}) {
    auto p = start(exe, {"--case", bad, "--output", dir_ + "/" + exe}, exe + ".log");
    EXPECT_EQ(p->wait(10), 1) << exe;
    const std::string log = p->log();
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << exe << ": " << log;
    EXPECT_EQ(log, exe + ": error: " + bad + ":8: fluid.density = -1000: must be positive\n");
  }
}

// l0 = 1 nm in the coarse water entry: about 2e17 particles. fluid_mps refuses it from the case
// alone, naming the field, the count and the memory, before allocating anything.
TEST_F(Executables, AbsurdResolutionIsRefusedBeforeAllocating) {
  const std::string file =
      std::string(MPSFEM_SOURCE_DIR) + "/cases/water_entry_rigid_half_buoyant_coarse.case";
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  text.replace(text.find("l0: 0.008"), 9, "l0: 1e-9");
  const std::string tiny = dir_ + "/tiny.case";
  std::ofstream(tiny) << text;
  auto p = start("fluid_mps", {"--case", tiny, "--output", dir_}, "fluid.log");
  EXPECT_EQ(p->wait(5), 1);
  EXPECT_TRUE(std::regex_search(
      p->log(),
      std::regex("^fluid_mps: error: .*tiny.case: fluid.l0 = 1e-09: about 2.4e\\+17 "
                 "particles, [0-9.e+]+ GB, more than this machine's [0-9.]+ GB of memory\n$")))
      << p->log();
}

// Free ring of the paper's shell (E = 1 GPa, plane strain): three zero modes, then the n = 2, 3
// bending pairs at ring theory's 33.98 and 96.12 Hz (docs/reference/README.md) within 2%.
TEST_F(Executables, StructureFemPrintsTheRingFrequencies) {
  auto p = start("structure_fem",
                 {"--case", kCases + "ring_frame_1gpa.case", "--output", dir_, "--modes", "7"},
                 "modes.log");
  ASSERT_EQ(p->wait(30), 0) << p->log();
  std::vector<double> f;
  std::istringstream lines(p->log());
  for (std::string line; std::getline(lines, line);)
    if (std::regex_match(line, std::regex("[0-9.eE+-]+"))) f.push_back(std::stod(line));
  ASSERT_EQ(f.size(), 7u) << p->log();
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::fabs(f[k]), 1e-3) << "zero mode " << k;
  for (int k = 3; k < 5; ++k) EXPECT_NEAR(f[k], 33.98, 0.02 * 33.98);
  for (int k = 5; k < 7; ++k) EXPECT_NEAR(f[k], 96.12, 0.02 * 96.12);
  EXPECT_EQ(read_csv(dir_ + "/modes.csv").at("frequency_hz").size(), 7u);
}

// The cantilever: static tip deflection P L^3 / (3 E I) (frames are exact to round-off and the
// shear-free beam theory); a suddenly applied load swings the undamped tip to twice that.
TEST_F(Executables, StructureFemStaticAndTransientCantilever) {
  const double EI = 2e11 * std::pow(0.05, 3) / 12.0, deflection = 1000.0 / (3.0 * EI);
  const std::string file = kCases + "cantilever_frame.case";
  auto s =
      start("structure_fem", {"--case", file, "--output", dir_ + "/static", "--analysis", "static"},
            "static.log");
  std::filesystem::create_directories(dir_ + "/static");
  std::filesystem::create_directories(dir_ + "/transient");
  ASSERT_EQ(s->wait(30), 0) << s->log();
  EXPECT_NEAR(-read_csv(dir_ + "/static/structure_series.csv").at("tip_dy").back(), deflection,
              1e-6 * deflection);
  auto t = start("structure_fem",
                 {"--case", file, "--output", dir_ + "/transient", "--analysis", "transient"},
                 "transient.log");
  ASSERT_EQ(t->wait(60), 0) << t->log();
  const auto tip = read_csv(dir_ + "/transient/structure_series.csv").at("tip_dy");
  const double lowest = *std::min_element(tip.begin(), tip.end());
  // The first mode carries 97% of a tip load's static deflection; the higher modes' phases
  // move the peak by a few percent (1.965 measured): within 5% of the single-mode factor 2.
  EXPECT_NEAR(-lowest, 2.0 * deflection, 0.05 * 2.0 * deflection);
  EXPECT_NE(start("structure_fem", {"--case", file, "--output", dir_, "--analysis", "modal"},
                  "bad_analysis.log")
                ->wait(10),
            0);
}

// The held cylinder of standin_held over tcp on the loopback, with the run's CURVE keys: the
// same bits as over ipc; and tcp without keys is refused by every process, before it listens or
// connects.
TEST_F(Executables, CoupledRunOverTcpGivesTheSameResultsAsIpc) {
  const std::string file = kCases + "standin_held.case";
  const std::string keys = dir_ + "/keys";
  ASSERT_EQ(start("coupler", {"--make-keys", keys}, "make_keys.log")->wait(10), 0);
  auto run = [&](const std::string& endpoint, const std::string& out) {
    std::filesystem::create_directories(out);
    std::vector<std::unique_ptr<Process>> ps;
    for (const std::string exe : {"coupler", "hydrostatic_fluid", "structure_rigid"})
      ps.push_back(start(exe,
                         {"--case", file, "--output", out, "--endpoint", endpoint, "--keys", keys},
                         std::filesystem::path(out).filename().string() + "_" + exe + ".log"));
    for (auto& p : ps) EXPECT_EQ(p->wait(60), 0) << p->log();
    std::ifstream in(out + "/structure_series.csv");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const int port = 20000 + ::getpid() % 20000;
  const std::string tcp = run("tcp://127.0.0.1:" + std::to_string(port), dir_ + "/tcp");
  const std::string ipc = run("ipc://" + dir_ + "/c.sock", dir_ + "/ipc");
  EXPECT_GT(std::count(tcp.begin(), tcp.end(), '\n'), 10);
  EXPECT_EQ(tcp, ipc);
  for (const std::string exe : {"coupler", "structure_rigid"}) {
    auto p = start(exe, {"--case", file, "--output", dir_, "--endpoint", "tcp://127.0.0.1:1"},
                   exe + "_no_keys.log");
    EXPECT_EQ(p->wait(10), 1);
    EXPECT_NE(p->log().find("is tcp: it needs the run's CURVE keys"), std::string::npos)
        << p->log();
  }
}

TEST_F(Executables, ConnectTimeoutIsAClearErrorOnBothSides) {
  const std::string file = edited("standin_held", "coupling { max_dt: 0.001 }",
                                  "coupling { max_dt: 0.001 connect_timeout: 0.5 }");
  // A coupler that no participant joins, and a participant that finds no coupler.
  auto coupler = start(
      "coupler", {"--case", file, "--output", dir_, "--endpoint", "ipc://" + dir_ + "/c.sock"},
      "coupler.log");
  auto alone =
      start("structure_rigid",
            {"--case", file, "--output", dir_, "--endpoint", "ipc://" + dir_ + "/nobody.sock"},
            "structure_rigid.log");
  EXPECT_EQ(coupler->wait(5), 1);
  EXPECT_NE(coupler->log().find("no fluid participant joined within 0.5"), std::string::npos)
      << coupler->log();
  EXPECT_EQ(alone->wait(5), 1);
  EXPECT_NE(alone->log().find("the coupler has been silent for more than 0.5"), std::string::npos)
      << alone->log();
}

// The stand-in fluid stops as a runaway once the rising body passes 0.2 m/s (at t = 0.02 s):
// its SOLVER_FAILURE reaches the coupler, which stops the structure with the fluid's reason.
TEST_F(Executables, SolverFailureIsRelayedToTheOtherSolver) {
  const std::string file = edited("standin_free", "l0: 0.002", "l0: 0.002 max_velocity: 0.2");
  const std::string endpoint = "ipc://" + dir_ + "/c.sock";
  auto coupler =
      start("coupler", {"--case", file, "--output", dir_, "--endpoint", endpoint}, "coupler.log");
  auto fluid = start("hydrostatic_fluid",
                     {"--case", file, "--output", dir_, "--endpoint", endpoint}, "fluid.log");
  auto structure =
      start("structure_rigid", {"--case", file, "--output", dir_, "--endpoint", endpoint},
            "structure.log");
  EXPECT_EQ(fluid->wait(10), 1);
  EXPECT_EQ(coupler->wait(10), 1);
  EXPECT_NE(structure->wait(10), 0);
  const std::string reason = "above the runaway limit 0.200000 m/s";
  EXPECT_NE(fluid->log().find(reason), std::string::npos) << fluid->log();
  EXPECT_NE(coupler->log().find("fluid participant (hydrostatic_fluid) failed: interface point"),
            std::string::npos)
      << coupler->log();
  EXPECT_NE(structure->log().find(reason), std::string::npos) << structure->log();
  // The structure's results up to the failure are kept: it rose at g for about 0.02 s.
  const auto s = read_csv(dir_ + "/structure_series.csv");
  ASSERT_GT(s.at("t").size(), 10u);
  EXPECT_NEAR(s.at("vy").back(), kG * s.at("t").back(), 0.01 * kG * s.at("t").back());
}

// A stranger's hello of 20 MiB (well formed, far above what the case's interface can need) is
// cut off by ZeroMQ before the coupler reads or parses it: the run goes on stepping, no coupling
// step taking more than 0.25 s (a 200 MiB hello stalled the coupler about 3 s before, past the
// participant timeout), and the participants are none the wiser.
TEST_F(Executables, OversizedHelloIsCutOffAndTheRunGoesOn) {
  auto r = mpsfem::testing::launch(kCases + "standin_long.case", "hydrostatic_fluid",
                                   "structure_rigid", "oversized_" + std::to_string(::getpid()));
  ASSERT_TRUE(mpsfem::testing::joined(r)) << r.coupler->log();
  mpsfem::wire::Envelope big;
  big.set_protocol_version(mpsfem::transport::kProtocolVersion);
  big.mutable_hello()->set_role(mpsfem::wire::FLUID);
  big.mutable_hello()->set_solver_name("stranger");
  auto* positions = big.mutable_hello()->mutable_interface()->mutable_positions();
  positions->Resize(20 << 17, 0.5);  // 2.6 M doubles: 20 MiB
  zmq::context_t ctx(1);
  mpsfem::transport::Link stranger(ctx, {"ipc://" + r.out + "/coupler.sock"}, "fluid");
  const auto rows = [&] {
    const auto c = read_csv(r.out + "/coupler_series.csv");
    const auto t = c.find("t");
    return t == c.end() ? std::size_t{0} : t->second.size();
  };
  // Joining does not wait for the coupler's series: its header and first rows come a little later.
  mpsfem::testing::within(10.0, [&] { return rows() > 0; });
  const std::size_t before = rows();
  ASSERT_GT(before, 0u) << r.coupler->log();
  stranger.send(big);
  std::this_thread::sleep_for(std::chrono::seconds(2));     // the run's own pace, not an ordering
  EXPECT_EQ(r.coupler->wait(0.0), -1) << r.coupler->log();  // still running
  const auto c = read_csv(r.out + "/coupler_series.csv");
  ASSERT_GT(c.at("t").size(), before + 100);
  double slowest = 0.0;
  for (std::size_t k = before; k < c.at("step_seconds").size(); ++k)
    slowest = std::max(slowest, c.at("step_seconds")[k]);
  EXPECT_LT(slowest, 0.25);
  r.coupler->kill(SIGTERM);
  EXPECT_EQ(r.coupler->wait(5), 1);
  EXPECT_EQ(r.coupler->log().find("refused"), std::string::npos) << r.coupler->log();
}

// Every executable, waiting for a coupler that is not there (or, the coupler, for participants
// that do not come), ends within a second of SIGTERM, saying so; and none of them opens a case
// that is a FIFO (where open() would block for ever, deaf to SIGTERM): refused at once.
TEST_F(Executables, EveryExecutableEndsWithinASecondOfSigterm) {
  const std::string fifo = dir_ + "/fifo.case";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string coarse = std::string(MPSFEM_SOURCE_DIR) + "/cases/";
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"coupler", kCases + "standin_long.case"},
      {"fluid_mps", coarse + "water_entry_rigid_half_buoyant_coarse.case"},
      {"structure_fem", coarse + "water_entry_elastic_e1_frame_coarse.case"},
      {"structure_rigid", coarse + "water_entry_rigid_half_buoyant_coarse.case"}};
  for (const auto& [exe, file] : runs) {
    auto p = start(exe,
                   {"--case", file, "--output", dir_ + "/" + exe, "--endpoint",
                    "ipc://" + dir_ + "/nobody.sock"},
                   exe + ".log");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ASSERT_EQ(p->wait(0.0), -1) << exe << " ended before the signal: " << p->log();
    p->kill(SIGTERM);
    EXPECT_EQ(p->wait(1.0), 1) << exe << " still running 1 s after SIGTERM";
    EXPECT_NE(p->log().find(exe + ": error: interrupted by signal 15"), std::string::npos)
        << p->log();
    auto f = start(exe, {"--case", fifo, "--output", dir_ + "/" + exe}, exe + "_fifo.log");
    EXPECT_EQ(f->wait(1.0), 1) << exe << " blocked on a FIFO case";
    EXPECT_EQ(f->log(), exe + ": error: " + fifo +
                            ": not a regular file (a FIFO); a case is a "
                            "text file\n");
  }
}

// A coupler stopped (SIGSTOP) past the participants' patience: they leave, blaming its silence;
// continued, it finds its own wait took far longer than it asked for and names itself, not the
// participant it then finds gone.
TEST_F(Executables, StoppedAndContinuedCouplerBlamesItself) {
  auto r = mpsfem::testing::launch(kCases + "standin_long.case", "hydrostatic_fluid",
                                   "structure_rigid", "stopped_" + std::to_string(::getpid()));
  // Stepping, past the welcomes (a participant waits for its welcome the connect timeout).
  ASSERT_TRUE(mpsfem::testing::within(10.0, [&] {
    const auto c = read_csv(r.out + "/coupler_series.csv");
    return c.contains("t") && c.at("t").size() > 10;
  })) << r.coupler->log();
  r.coupler->kill(SIGSTOP);
  // Both leave 3 s (coupling.participant_timeout) after the coupler's last word.
  EXPECT_EQ(r.fluid->wait(10), 1) << r.fluid->log();
  EXPECT_EQ(r.structure->wait(5), 1) << r.structure->log();
  EXPECT_NE(r.fluid->log().find("the coupler has been silent"), std::string::npos)
      << r.fluid->log();
  r.coupler->kill(SIGCONT);
  EXPECT_EQ(r.coupler->wait(3), 1) << r.coupler->log();
  EXPECT_NE(r.coupler->log().find("coupler: error: the coupler did not run for"), std::string::npos)
      << r.coupler->log();
  std::ifstream verdict(r.out + "/coupler_verdict.txt");
  std::stringstream text;
  text << verdict.rdbuf();
  EXPECT_NE(text.str().find("status: failed\nfailed: coupler\nrole: coupler\n"), std::string::npos)
      << text.str();
}

// The conservative transfer (particle forces lumped to the nodes) keeps the fluid's total force
// exactly: Archimedes' buoyancy on the held half-submerged cylinder, and no mismatch at all.
TEST_F(Executables, ConservativeTransferCarriesArchimedesExactly) {
  const std::string file = edited("standin_held", "coupling { max_dt: 0.001 }",
                                  "coupling { max_dt: 0.001 force_transfer: CONSERVATIVE }");
  auto r = mpsfem::testing::launch(file, "hydrostatic_fluid", "structure_rigid", "conservative");
  ASSERT_EQ(r.coupler->wait(60), 0) << r.coupler->log();
  ASSERT_EQ(r.structure->wait(5), 0) << r.structure->log();
  const auto c = read_csv(r.out + "/coupler_series.csv");
  const auto s = read_csv(r.out + "/structure_series.csv");
  const double expected = kRho * kG * 0.5 * std::numbers::pi * kR * kR;
  EXPECT_NEAR(s.at("fy").back(), expected, 0.01 * expected);
  EXPECT_NEAR(s.at("fy").back(), c.at("fy_fluid").back(), 1e-9 * expected);
  for (double m : c.at("mismatch")) EXPECT_LT(m, 1e-12);
}

// A half-buoyant elastic ring at the still-water level floats in equilibrium (its weight is the
// buoyancy of its submerged half): with Eq. 23's minimum every coupling step is the shell's own
// stable step and nothing subcycles; with subcycling the coupling step is max_dt and the
// structure takes as many substeps as its limit needs. Either way the ring stays where it is.
TEST_F(Executables, BothStepRulesKeepTheFloatingRingInEquilibrium) {
  for (const std::string rule : {"MINIMUM", "SUBCYCLE"}) {
    const std::string file =
        edited("standin_ring", "time_step_rule: MINIMUM", "time_step_rule: " + rule);
    auto r = mpsfem::testing::launch(file, "hydrostatic_fluid", "structure_fem", "ring_" + rule);
    ASSERT_EQ(r.coupler->wait(120), 0) << r.coupler->log();
    ASSERT_EQ(r.structure->wait(5), 0) << r.structure->log();
    const auto c = read_csv(r.out + "/coupler_series.csv");
    const auto s = read_csv(r.out + "/structure_series.csv");
    const auto& dt = c.at("dt");
    const auto& sub = c.at("subcycles");
    if (rule == "MINIMUM") {
      EXPECT_LT(dt.front(), 1e-4);  // the shell's Eqs. 21-22 limit, far below max_dt
      for (double n : sub) EXPECT_EQ(n, 1.0);
    } else {
      EXPECT_DOUBLE_EQ(dt.front(), 5e-4);
      EXPECT_GT(sub.front(), 5.0);
    }
    EXPECT_NEAR(s.at("t").back(), 0.02, 1e-12);
    // Weight 4.750 kg/m * g against Archimedes 4.752 kg/m * g: the centre stays within 10 um
    // (3.7 um with either rule, measured) and the buoyancy carries the weight within 1% (0.3%).
    EXPECT_LT(std::fabs(s.at("y").back() - s.at("y").front()), 1e-5) << rule;
    const double weight = 7000.0 * 0.002 * 2.0 * std::numbers::pi * 0.054 * kG;
    EXPECT_NEAR(s.at("fy").back(), weight, 0.01 * weight) << rule;
  }
}

}  // namespace
