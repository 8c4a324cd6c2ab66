// Case files: bad input stops with one line naming file, line and field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "case.pb.h"
#include "common/case_loader.hpp"
#include "common/error.hpp"
#include "common/schema_range.hpp"

namespace {

const std::string kGood = R"(name: "t"
end_time: 0.1
gravity { y: -9.81 }
fluid {
  density: 1000
  l0: 0.01
  tank { lower { x: 0 y: 0 } upper { x: 1 y: 1 } }
  water { lower { x: 0 y: 0 } upper { x: 0.5 y: 0.5 } }
}
)";

std::string error_of(const std::string& text) {
  // One file per test: ctest runs the tests of this suite in parallel processes.
  const std::string path = ::testing::TempDir() + "/case_under_test_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                           ".case";
  std::ofstream(path) << text;
  std::string error;
  try {
    mpsfem::load_case(path);
  } catch (const mpsfem::UserError& e) {
    error = e.what();
  }
  std::filesystem::remove(path);
  return error;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  return s.replace(s.find(from), from.size(), to);
}

TEST(CaseLoader, AcceptsAValidCase) {
  EXPECT_EQ(error_of(kGood), "");
}

TEST(CaseLoader, UnknownFieldNamesLineAndField) {
  const std::string e = error_of(replace(kGood, "l0: 0.01", "l0: 0.01\n  viscosity: 1"));
  EXPECT_NE(e.find(".case:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("viscosity"), std::string::npos) << e;
}

TEST(CaseLoader, NegativeDensityNamesLineFieldAndValue) {
  const std::string e = error_of(replace(kGood, "density: 1000", "density: -1000"));
  EXPECT_NE(e.find(":5: fluid.density = -1000: must be positive"), std::string::npos) << e;
}

TEST(CaseLoader, ZeroSpacingIsRefused) {
  const std::string e = error_of(replace(kGood, "l0: 0.01", "l0: 0"));
  EXPECT_NE(e.find(":6: fluid.l0 = 0: must be positive"), std::string::npos) << e;
}

TEST(CaseLoader, MissingRequiredValueNamesTheField) {
  const std::string e = error_of(replace(kGood, "  density: 1000\n", ""));
  EXPECT_NE(e.find("fluid.density: missing"), std::string::npos) << e;
}

TEST(CaseLoader, WaterOutsideTheTankIsRefused) {
  const std::string e = error_of(replace(kGood, "x: 0.5 y: 0.5", "x: 1.5 y: 0.5"));
  EXPECT_NE(e.find("fluid.water[0]: water lies outside fluid.tank"), std::string::npos) << e;
}

TEST(CaseLoader, CflOutsideItsRangeIsRefused) {
  const std::string e = error_of(replace(kGood, "l0: 0.01", "l0: 0.01\n  cfl: 1.5"));
  EXPECT_NE(e.find(":7: fluid.cfl = 1.5"), std::string::npos) << e;
}

TEST(CaseLoader, DivergenceRelaxationOfZeroIsRefused) {
  const std::string e =
      error_of(replace(kGood, "l0: 0.01", "l0: 0.01\n  divergence_relaxation: 0"));
  EXPECT_NE(e.find(":7: fluid.divergence_relaxation = 0: must lie in (0, 1]"), std::string::npos)
      << e;
}

std::string gate_case() {
  std::ifstream in(std::string(MPSFEM_SOURCE_DIR) + "/cases/elastic_gate_coarse.case");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(CaseLoader, PlateGivesTheBeamItsGeometryOnce) {
  EXPECT_EQ(error_of(gate_case()), "");
  const std::string twice =
      replace(gate_case(), "    elements: 50", "    elements: 50\n    thickness: 0.005");
  const std::string e = error_of(twice);
  EXPECT_NE(e.find("structure.fem.thickness: is given by body.plate.thickness"), std::string::npos)
      << e;
  const std::string rooted = replace(gate_case(), "beam {}", "beam { length: 0.079 }");
  EXPECT_NE(error_of(rooted).find("structure.fem.beam.length: is given by body.plate.length"),
            std::string::npos)
      << error_of(rooted);
}

TEST(CaseLoader, PlateThinnerThanTheSpacingIsRefused) {
  const std::string e = error_of(replace(gate_case(), "thickness: 0.005", "thickness: 0.001"));
  EXPECT_NE(e.find("body.plate.thickness: is smaller than fluid.l0"), std::string::npos) << e;
}

TEST(CaseLoader, NonFiniteNumbersAnywhereAreRefusedWithTheirLine) {
  EXPECT_NE(error_of(replace(kGood, "y: -9.81", "y: -inf"))
                .find(":3: gravity.y = -inf: must be a finite number"),
            std::string::npos);
  const std::string e =
      error_of(replace(kGood, "upper { x: 0.5 y: 0.5 }", "upper { x: 0.5 y: nan }"));
  EXPECT_NE(e.find(":8: fluid.water[0].upper.y = nan: must be a finite number"), std::string::npos)
      << e;
}

TEST(CaseLoader, OutOfRangeCountsNameTheRange) {
  const std::string e = error_of(replace(kGood, "l0: 0.01", "l0: 0.01\n  threads: -4"));
  EXPECT_NE(e.find(":7: fluid.threads = -4: must lie in [0, 4096]"), std::string::npos) << e;
  const std::string n = error_of(replace(gate_case(), "elements: 50", "elements: 2000000000"));
  EXPECT_NE(n.find("structure.fem.elements = 2e+09: must lie in [1, 1e7]"), std::string::npos) << n;
}

TEST(CaseLoader, LongNameIsRefused) {
  const std::string e =
      error_of(replace(kGood, "name: \"t\"", "name: \"" + std::string(5000, 'x') + "\""));
  EXPECT_NE(e.find(":1: name: 5000 characters, at most 100"), std::string::npos)
      << e.substr(0, 200);
  EXPECT_LT(e.size(), 200u);
}

// Geometry is checked by the shared loader, so every executable refuses it before any starts.
TEST(CaseLoader, BodyOutsideTheTankOrInAnObstacleIsRefused) {
  const std::string gate = gate_case();
  std::string e = error_of(replace(gate, "root { x: 0.1025 y: 0.0815 } length: 0.079",
                                   "root { x: 0.1025 y: 0.0815 } length: 0.1"));
  EXPECT_NE(e.find(": body.plate: reaches outside fluid.tank"), std::string::npos) << e;
  // The fuzzer's input: a length of 1.8e90 l0 (once a float-to-int overflow in the check).
  e = error_of(replace(gate, "root { x: 0.1025 y: 0.0815 } length: 0.079",
                       "root { x: 0.1025 y: 0.0815 } length: 1.8e88"));
  EXPECT_NE(e.find(": body.plate: reaches outside fluid.tank"), std::string::npos) << e;
  e = error_of(replace(gate, "angle: -90", "angle: 90"));
  EXPECT_NE(e.find(": body.plate: overlaps fluid.obstacles[0]"), std::string::npos) << e;
  e = error_of(replace(gate, "obstacles { lower { x: 0.1 y: 0.0815 } upper { x: 0.105 y: 0.16 } }",
                       "obstacles { lower { x: 0.1 y: 0.0815 } upper { x: 0.405 y: 0.16 } }"));
  EXPECT_NE(e.find(": fluid.obstacles[0]: lies outside fluid.tank"), std::string::npos) << e;
}

TEST(CaseLoader, SolverInTheWrongRoleIsRefused) {
  const std::string e =
      error_of(replace(gate_case(), "solver: \"structure_fem\"", "solver: \"fluid_mps\""));
  EXPECT_NE(e.find("structure.solver = \"fluid_mps\": is not a structure solver"),
            std::string::npos)
      << e;
}

// Every (range) of the schema is an interval, and every default lies in its field's range: the
// loader checks only the values a case gives, so a default outside would pass unchecked.
void check_schema_ranges(const google::protobuf::Descriptor& d, std::set<std::string>& seen,
                         int& ranged) {
  if (!seen.insert(d.full_name()).second) return;
  for (int i = 0; i < d.field_count(); ++i) {
    const google::protobuf::FieldDescriptor& f = *d.field(i);
    if (f.message_type()) {
      check_schema_ranges(*f.message_type(), seen, ranged);
      continue;
    }
    std::optional<mpsfem::Interval> range;
    EXPECT_NO_THROW(range = mpsfem::schema_range(f)) << f.full_name();
    if (!range) continue;
    ++ranged;
    if (!f.has_default_value()) continue;
    const double v = f.cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE
                         ? f.default_value_double()
                         : f.default_value_int32();
    EXPECT_TRUE(range->contains(v)) << f.full_name() << " = " << v << " outside " << range->text;
  }
}

TEST(CaseSchema, DefaultsLieInTheirRanges) {
  std::set<std::string> seen;
  int ranged = 0;
  check_schema_ranges(*mpsfem::config::Case::descriptor(), seen, ranged);
  EXPECT_GE(ranged, 59);  // 59 ranged fields when this was written; fewer: the walk missed some
}

TEST(CaseSchema, IntervalsParseAndTheirEndsCount) {
  const auto open = mpsfem::parse_interval("(0, 1]");
  ASSERT_TRUE(open);
  EXPECT_FALSE(open->contains(0.0));
  EXPECT_TRUE(open->contains(1.0));
  EXPECT_TRUE(open->contains(1e-300));
  EXPECT_EQ(open->requirement(), "must lie in (0, 1]");
  EXPECT_EQ(mpsfem::parse_interval("(0, inf)")->requirement(), "must be positive");
  EXPECT_EQ(mpsfem::parse_interval("[0, inf)")->requirement(), "must not be negative");
  EXPECT_TRUE(mpsfem::parse_interval("[-inf, inf]")->contains(-1e308));
  for (const char* bad : {"", "0, 1", "(1, 0)", "(a, 1)", "(0 1)", "(0, 1", "(nan, 1)", "(0,, 1)"})
    EXPECT_FALSE(mpsfem::parse_interval(bad)) << bad;
}

TEST(CaseLoader, MissingFileIsAClearError) {
  try {
    mpsfem::load_case("/nonexistent/x.case");
    FAIL();
  } catch (const mpsfem::UserError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.case: cannot open case file");
  }
}

}  // namespace
