// Case files: bad input stops with one line naming file, line and field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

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
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/x.case: cannot open case file: No such file or directory");
  }
}

}  // namespace

// A rigid polygon body in kGood's tank: a wedge of 30 degrees deadrise, keel at (0.5, 0.5).
const std::string kWedge = kGood + R"(structure { rigid { density: 500 } }
coupling { max_dt: 0.001 }
body {
  polygon {
    points { x: 0.5 y: 0.5 }
    points { x: 0.6 y: 0.557735 }
    points { x: 0.6 y: 0.6 }
    points { x: 0.4 y: 0.6 }
    points { x: 0.4 y: 0.557735 }
  }
  pressure_sensors { name: "keel" at { x: 0.5 y: 0.5 } width: 0.02 }
}
)";

mpsfem::config::Case load_text(const std::string& text, const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name + ".case";
  std::ofstream(path) << text;
  mpsfem::config::Case cfg = mpsfem::load_case(path);
  std::filesystem::remove(path);
  return cfg;
}

TEST(CaseLoaderPolygon, AcceptsAWedgeAndTurnsAClockwiseOutline) {
  EXPECT_EQ(error_of(kWedge), "");
  // The same points in the other order come back counter-clockwise: as given the first time.
  std::string clockwise = kWedge;
  const auto begin = clockwise.find("    points"), end = clockwise.find("  }\n  pressure");
  std::istringstream lines(clockwise.substr(begin, end - begin));
  std::vector<std::string> points;
  for (std::string line; std::getline(lines, line);) points.insert(points.begin(), line);
  std::string reversed;
  for (const std::string& p : points) reversed += p + "\n";
  clockwise.replace(begin, end - begin, reversed);
  const auto ccw = load_text(kWedge, "ccw"), cw = load_text(clockwise, "cw");
  ASSERT_EQ(cw.body().polygon().points_size(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(cw.body().polygon().points(i).x(), ccw.body().polygon().points(i).x());
    EXPECT_EQ(cw.body().polygon().points(i).y(), ccw.body().polygon().points(i).y());
  }
  EXPECT_EQ(ccw.body().polygon().points(1).x(), 0.6);
}

TEST(CaseLoaderPolygon, CrossingEdgesAreRefused) {
  // The deck's two corners swapped: a bow tie.
  const std::string e =
      error_of(replace(kWedge, "points { x: 0.6 y: 0.6 }\n    points { x: 0.4 y: 0.6 }",
                       "points { x: 0.4 y: 0.6 }\n    points { x: 0.6 y: 0.6 }"));
  EXPECT_NE(e.find("body.polygon: edges"), std::string::npos) << e;
  EXPECT_NE(e.find("cross"), std::string::npos) << e;
}

TEST(CaseLoaderPolygon, PointsCloserThanHalfTheSpacingAreRefused) {
  const std::string e =
      error_of(replace(kWedge, "points { x: 0.6 y: 0.6 }", "points { x: 0.6 y: 0.56 }"));
  EXPECT_NE(e.find("body.polygon.points[2] = (0.6, 0.56): is closer than fluid.l0 / 2"),
            std::string::npos)
      << e;
}

TEST(CaseLoaderPolygon, FewerThanThreePointsAreRefused) {
  const std::string two =
      replace(replace(kWedge, "    points { x: 0.6 y: 0.6 }\n", ""),
              "    points { x: 0.4 y: 0.6 }\n    points { x: 0.4 y: 0.557735 }\n", "");
  const std::string e = error_of(replace(two, "    points { x: 0.6 y: 0.557735 }\n", ""));
  EXPECT_NE(e.find("body.polygon.points: 1 points, a closed outline needs at least 3"),
            std::string::npos)
      << e;
}

TEST(CaseLoaderPolygon, OutlineOutsideTheTankOrInAnObstacleIsRefused) {
  const std::string unsensed = replace(
      kWedge, "  pressure_sensors { name: \"keel\" at { x: 0.5 y: 0.5 } width: 0.02 }\n", "");
  std::string e =
      error_of(replace(unsensed, "points { x: 0.5 y: 0.5 }", "points { x: 0.5 y: -0.1 }"));
  EXPECT_NE(e.find("body.polygon: reaches outside fluid.tank"), std::string::npos) << e;
  const std::string with_block =
      replace(kWedge, "  water {",
              "  obstacles { lower { x: 0.45 y: 0.52 } upper { x: 0.55 y: 0.7 } }\n  water {");
  e = error_of(with_block);
  EXPECT_NE(e.find("body.polygon: overlaps fluid.obstacles[0]"), std::string::npos) << e;
  // An obstacle outline (a baffle at an angle) that crosses the body.
  const std::string with_baffle =
      replace(kWedge, "  water {",
              "  obstacle_outlines { points { x: 0.3 y: 0.45 } points { x: 0.7 y: 0.6 } "
              "points { x: 0.69 y: 0.63 } }\n  water {");
  e = error_of(with_baffle);
  EXPECT_NE(e.find("body.polygon: overlaps fluid.obstacle_outlines[0]"), std::string::npos) << e;
}

TEST(CaseLoaderPolygon, PointsFromACsvFileBesideTheCase) {
  const std::string dir = ::testing::TempDir() + "/polygon_csv_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/section.csv") << "# a wedge, keel first\n0, 0\n0.1, 0.057735  # flank\n"
                                         "0.1,0.1\n-0.1, 0.1\n-0.1, 0.057735\n";
  const std::string body = kGood + R"(structure { rigid { density: 500 } }
coupling { max_dt: 0.001 }
body { polygon { file: "section.csv" offset { x: 0.5 y: 0.5 } } }
)";
  std::ofstream(dir + "/wedge.case") << body;
  const auto cfg = mpsfem::load_case(dir + "/wedge.case");
  ASSERT_EQ(cfg.body().polygon().points_size(), 5);
  EXPECT_DOUBLE_EQ(cfg.body().polygon().points(1).x(), 0.6);
  EXPECT_DOUBLE_EQ(cfg.body().polygon().points(1).y(), 0.557735);
  // A malformed line names the CSV file and its line; a missing file names the field.
  std::ofstream(dir + "/section.csv", std::ios::app) << "0.2; x\n";
  std::string e;
  try {
    mpsfem::load_case(dir + "/wedge.case");
  } catch (const mpsfem::UserError& err) {
    e = err.what();
  }
  EXPECT_NE(e.find("section.csv:7: expected two finite numbers"), std::string::npos) << e;
  std::filesystem::remove(dir + "/section.csv");
  try {
    mpsfem::load_case(dir + "/wedge.case");
  } catch (const mpsfem::UserError& err) {
    e = err.what();
  }
  EXPECT_NE(e.find("body.polygon.file = \"section.csv\": cannot open"), std::string::npos) << e;
  std::filesystem::remove_all(dir);
}

TEST(CaseLoaderPolygon, PointsAndFileTogetherAreRefused) {
  const std::string e =
      error_of(replace(kWedge, "  polygon {\n", "  polygon {\n    file: \"a.csv\"\n"));
  EXPECT_NE(e.find("body.polygon.file: is given beside points"), std::string::npos) << e;
}

TEST(CaseLoaderPolygon, SensorOffTheOutlineIsRefused) {
  const std::string e = error_of(replace(kWedge, "at { x: 0.5 y: 0.5 }", "at { x: 0.5 y: 0.45 }"));
  EXPECT_NE(e.find("body.pressure_sensors[0].at = (0.5, 0.45): 0.05 m from the body's outline"),
            std::string::npos)
      << e;
}

TEST(CaseLoaderPolygon, RigidMassIsGivenOnce) {
  std::string e = error_of(replace(kWedge, "density: 500", "density: 500 mass: 3"));
  EXPECT_NE(e.find("structure.rigid.mass: is given by structure.rigid.density"), std::string::npos)
      << e;
  e = error_of(replace(kWedge, "density: 500", "density: 500 surface_nodes: 40"));
  EXPECT_NE(e.find("structure.rigid.surface_nodes: is given by the fluid's wall particles"),
            std::string::npos)
      << e;
  e = error_of(replace(kWedge, "rigid { density: 500 }",
                       "solver: \"structure_fem\" fem { youngs_modulus: 1e9 density: 7000 "
                       "thickness: 0.01 elements: 20 ring {} }"));
  EXPECT_NE(e.find("body.polygon alone is rigid"), std::string::npos) << e;
}

// A strip (a plate bent at a keel) on frames, in kGood's tank.
const std::string kStrip = kGood + R"(structure {
  solver: "structure_fem"
  fem {
    youngs_modulus: 7e10 density: 2700 elements: 40
    strip {
      supports { at { x: 0.3 y: 0.6 } velocity { y: -1 } }
      supports { at { x: 0.7 y: 0.6 } velocity { y: -1 } }
      probes { name: "mid" at { x: 0.6 y: 0.55 } }
    }
  }
}
coupling { max_dt: 0.001 }
body {
  strip { points { x: 0.3 y: 0.6 } points { x: 0.5 y: 0.5 } points { x: 0.7 y: 0.6 } thickness: 0.02 }
}
)";

TEST(CaseLoaderStrip, AcceptsAStripOnFrames) {
  EXPECT_EQ(error_of(kStrip), "");
}

TEST(CaseLoaderStrip, SupportOffTheMidLineIsRefused) {
  const std::string e = error_of(replace(kStrip, "at { x: 0.7 y: 0.6 }", "at { x: 0.7 y: 0.7 }"));
  EXPECT_NE(e.find("structure.fem.strip.supports[1].at = (0.7, 0.7): 0.1 m off body.strip's "
                   "mid-line"),
            std::string::npos)
      << e;
}

TEST(CaseLoaderStrip, SupportsMovingApartAreRefused) {
  const std::string e = error_of(replace(kStrip, "at { x: 0.7 y: 0.6 } velocity { y: -1 }",
                                         "at { x: 0.7 y: 0.6 } velocity { y: -2 }"));
  EXPECT_NE(e.find("structure.fem.strip.supports[1].velocity: differs from supports[0]'s"),
            std::string::npos)
      << e;
}

TEST(CaseLoaderStrip, BendTooSharpForTheThicknessIsRefused) {
  // A hairpin: the faces of a 20 mm plate cross where it turns back 8 mm from its first run.
  const std::string e = error_of(
      replace(kStrip, "points { x: 0.3 y: 0.6 } points { x: 0.5 y: 0.5 } points { x: 0.7 y: 0.6 }",
              "points { x: 0.3 y: 0.5 } points { x: 0.7 y: 0.5 } points { x: 0.3 y: 0.508 }"));
  EXPECT_NE(e.find("body.strip: its faces cross"), std::string::npos) << e;
}

TEST(CaseLoaderStrip, FramesWithoutAStripAndAStripWithoutFramesAreRefused) {
  std::string e = error_of(replace(replace(kStrip, "  strip { points", "  polygon { points"),
                                   " thickness: 0.02 }", " }"));
  EXPECT_NE(e.find("body.polygon alone is rigid"), std::string::npos) << e;
  e = error_of(replace(kStrip, "points { x: 0.5 y: 0.5 } points { x: 0.7 y: 0.6 } ", ""));
  EXPECT_NE(e.find("body.strip.points: 1 points, a mid-line needs at least 2"), std::string::npos)
      << e;
}

// A square section meshed by Gmsh (a .geo written beside the case), on plane elements.
std::string gmsh_error(const std::string& geo, const std::string& fem_extra = "") {
  const std::string dir = ::testing::TempDir() + "/gmsh_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/square.geo") << geo;
  std::ofstream(dir + "/section.case") << kGood + R"(structure { solver: "structure_fem"
  fem { element: PLANE youngs_modulus: 1e9 density: 2000 gmsh { file: "square.geo" )" +
                                              fem_extra +
                                              R"( } } }
coupling { max_dt: 0.001 }
body { polygon { file: "square.geo" } }
)";
  std::string error;
  try {
    mpsfem::load_case(dir + "/section.case");
  } catch (const mpsfem::UserError& e) {
    error = e.what();
  }
  std::filesystem::remove_all(dir);
  return error;
}

// A 0.1 m square at (0.45-0.55, 0.55-0.65), 10 x 10 quadrilaterals unless `recombine` is off.
std::string square_geo(bool recombine, const std::string& groups) {
  return std::string(R"(SetFactory("Built-in");
Point(1) = {0.45, 0.55, 0}; Point(2) = {0.55, 0.55, 0}; Point(3) = {0.55, 0.65, 0};
Point(4) = {0.45, 0.65, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Transfinite Curve{1:4} = 11; Transfinite Surface{1};
)") + (recombine ? "Recombine Surface{1};\n" : "") +
         groups;
}

TEST(CaseLoaderGmsh, AcceptsASquareSectionWithItsGroups) {
  EXPECT_EQ(gmsh_error(square_geo(true, "Physical Curve(\"wetted\") = {1, 2, 3, 4};\n")), "");
}

TEST(CaseLoaderGmsh, TrianglesAreRefused) {
  const std::string e =
      gmsh_error(square_geo(false, "Physical Curve(\"wetted\") = {1, 2, 3, 4};\n"));
  EXPECT_NE(e.find("body.polygon.file = \""), std::string::npos) << e;
  EXPECT_NE(e.find("200 elements of type Triangle 3: plane elements are 4-node quadrilaterals"),
            std::string::npos)
      << e;
}

TEST(CaseLoaderGmsh, WettedGroupThatMissesPartOfTheOutlineIsRefused) {
  const std::string e = gmsh_error(square_geo(true, "Physical Curve(\"wetted\") = {1, 2, 3};\n"));
  EXPECT_NE(e.find("structure.fem.gmsh.wetted = \"wetted\": misses the outer boundary's node"),
            std::string::npos)
      << e;
}

TEST(CaseLoaderGmsh, MissingGroupsAndFilesAreNamed) {
  std::string e = gmsh_error(square_geo(true, ""));
  EXPECT_NE(e.find("structure.fem.gmsh.wetted = \"wetted\": no physical group of that name"),
            std::string::npos)
      << e;
  e = gmsh_error(square_geo(true, "Physical Curve(\"wetted\") = {1, 2, 3, 4};\n"),
                 "supports { group: \"clamp\" }");
  EXPECT_NE(e.find("structure.fem.gmsh.supports[0].group = \"clamp\": no physical group"),
            std::string::npos)
      << e;
  e = gmsh_error("Point(1) = {0, 0, 0}; Line(1) = {1, 2};\n");
  EXPECT_NE(e.find("Gmsh cannot read it"), std::string::npos) << e;
}
