#include "common/case_loader.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include "common/error.hpp"
#include "common/gmsh_mesh.hpp"
#include "common/polygon.hpp"
#include "common/schema_range.hpp"
#include "common/shapes.hpp"

namespace mpsfem {

namespace pb = google::protobuf;

namespace {

// Keeps the first parse error with its position.
class FirstError : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (message_.empty())
      message_ = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
  }
  const std::string& message() const { return message_; }

 private:
  std::string message_;
};

// A message of the case together with where it stands in the file, for error lines.
struct Section {
  const pb::Message* msg;
  const pb::TextFormat::ParseInfoTree* tree;  // null when the section was absent
  std::string path;
  int line;  // 1-based line of the section's opening, 0 when unknown
};

class Checker {
 public:
  explicit Checker(std::string file) : file_(std::move(file)) {}

  Section child(const Section& parent, const char* name, bool required) const {
    const pb::FieldDescriptor* fd = field(parent, name);
    const std::string path = join(parent, name);
    const bool present = parent.msg->GetReflection()->HasField(*parent.msg, fd);
    if (required && !present) fail(parent.line, path, "missing (required section)");
    const pb::TextFormat::ParseInfoTree* sub =
        present && parent.tree ? parent.tree->GetTreeForNested(fd, -1) : nullptr;
    return {&parent.msg->GetReflection()->GetMessage(*parent.msg, fd), sub, path,
            line_of(parent, fd, -1)};
  }

  Section element(const Section& parent, const char* name, int index) const {
    const pb::FieldDescriptor* fd = field(parent, name);
    const pb::TextFormat::ParseInfoTree* sub =
        parent.tree ? parent.tree->GetTreeForNested(fd, index) : nullptr;
    return {&parent.msg->GetReflection()->GetRepeatedMessage(*parent.msg, fd, index), sub,
            join(parent, name) + "[" + std::to_string(index) + "]", line_of(parent, fd, index)};
  }

  int count(const Section& s, const char* name) const {
    return s.msg->GetReflection()->FieldSize(*s.msg, field(s, name));
  }

  // A field without a default in the schema must be given.
  void require(const Section& s, const char* name) const {
    const pb::FieldDescriptor* fd = field(s, name);
    if (!fd->has_default_value() && !s.msg->GetReflection()->HasField(*s.msg, fd))
      fail(s.line, join(s, name), "missing (required)");
  }

  double value(const Section& s, const char* name) const {
    const pb::FieldDescriptor* fd = field(s, name);
    const pb::Reflection* r = s.msg->GetReflection();
    switch (fd->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_DOUBLE:
        return r->GetDouble(*s.msg, fd);
      case pb::FieldDescriptor::CPPTYPE_INT32:
        return r->GetInt32(*s.msg, fd);
      default:
        return std::numeric_limits<double>::quiet_NaN();
    }
  }

  // Value must be finite and strictly inside (lo, hi); closed ends when inclusive.
  void range(const Section& s, const char* name, double lo, double hi, bool inclusive,
             const char* why) const {
    const double v = value(s, name);
    const bool ok = std::isfinite(v) && (inclusive ? (v >= lo && v <= hi) : (v > lo && v < hi));
    if (!ok) {
      std::ostringstream os;
      os << join(s, name) << " = " << v << ": " << why;
      fail(line_of(s, field(s, name), -1), os.str());
    }
  }

  [[noreturn]] void fail(int line, const std::string& path, const std::string& why) const {
    fail(line, path + ": " + why);
  }
  [[noreturn]] void fail(int line, const std::string& text) const {
    throw UserError(file_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + text);
  }

  // Every number given in the section and in what it contains is finite (NaN and infinities
  // parse, but no field of a case means anything with them) and inside its field's range in the
  // schema (proto/options.proto; the defaults are, as a test checks).
  void values_everywhere(const Section& s) const {
    const pb::Reflection* r = s.msg->GetReflection();
    std::vector<const pb::FieldDescriptor*> fields;
    r->ListFields(*s.msg, &fields);
    for (const pb::FieldDescriptor* fd : fields) {
      if (fd->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
        if (!fd->is_repeated()) {
          values_everywhere(child(s, fd->name().c_str(), false));
        } else {
          for (int i = 0; i < r->FieldSize(*s.msg, fd); ++i)
            values_everywhere(element(s, fd->name().c_str(), i));
        }
      } else if (!fd->is_repeated()) {
        const double v = value(s, fd->name().c_str());
        std::string why;
        if (fd->cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE && !std::isfinite(v))
          why = "must be a finite number";
        else if (const std::optional<Interval>& range = schema_range(*fd);
                 range && !range->contains(v))
          why = range->requirement();
        if (!why.empty()) {
          std::ostringstream os;
          os << join(s, fd->name().c_str()) << " = " << v << ": " << why;
          fail(line_of(s, fd, -1), os.str());
        }
      }
    }
  }

  static int line_of(const Section& s, const pb::FieldDescriptor* fd, int index) {
    if (!s.tree) return s.line;
    const pb::TextFormat::ParseLocation loc = s.tree->GetLocation(fd, index);
    return loc.line >= 0 ? loc.line + 1 : s.line;
  }

 private:
  static const pb::FieldDescriptor* field(const Section& s, const char* name) {
    const pb::FieldDescriptor* fd = s.msg->GetDescriptor()->FindFieldByName(name);
    if (!fd) throw std::logic_error(std::string("case schema has no field ") + name);
    return fd;
  }
  static std::string join(const Section& s, const char* name) {
    return s.path.empty() ? name : s.path + "." + name;
  }

  std::string file_;
};

void check_rectangle(const Checker& c, const Section& rect) {
  const Section lo = c.child(rect, "lower", true);
  const Section hi = c.child(rect, "upper", true);
  const auto& l = static_cast<const config::Vector&>(*lo.msg);
  const auto& u = static_cast<const config::Vector&>(*hi.msg);
  if (!(u.x() > l.x() && u.y() > l.y()))
    c.fail(hi.line, hi.path, "must lie above and to the right of " + lo.path);
}

void check_fluid(const Checker& c, const Section& fluid, bool coupled) {
  c.require(fluid, "density");
  c.require(fluid, "l0");
  const auto& f = static_cast<const config::Fluid&>(*fluid.msg);
  for (int i = 0; i < c.count(fluid, "probes"); ++i) {
    const Section probe = c.element(fluid, "probes", i);
    c.require(probe, "name");
    c.child(probe, "point", true);
  }
  for (int i = 0; i < c.count(fluid, "gauges"); ++i) {
    const Section gauge = c.element(fluid, "gauges", i);
    c.require(gauge, "name");
    c.require(gauge, "x");
  }
  if (!coupled || f.has_tank()) check_rectangle(c, c.child(fluid, "tank", true));
  if (f.outflow_x() != 0.0 && f.has_tank() &&
      !(f.outflow_x() > f.tank().lower().x() && f.outflow_x() < f.tank().upper().x()))
    c.range(fluid, "outflow_x", f.tank().lower().x(), f.tank().upper().x(), false,
            "must lie inside fluid.tank");
  for (int i = 0; i < c.count(fluid, "obstacles"); ++i) {
    const Section block = c.element(fluid, "obstacles", i);
    check_rectangle(c, block);
    const auto& o = static_cast<const config::Rectangle&>(*block.msg);
    if (std::min(o.upper().x() - o.lower().x(), o.upper().y() - o.lower().y()) < f.l0())
      c.fail(block.line, block.path, "is thinner than fluid.l0");
  }
  if (c.count(fluid, "water") == 0)
    c.fail(fluid.line, fluid.path + ".water", "at least one block is required");
  for (int i = 0; i < c.count(fluid, "water"); ++i) {
    const Section block = c.element(fluid, "water", i);
    check_rectangle(c, block);
    if (!f.has_tank()) continue;
    const auto& w = static_cast<const config::Rectangle&>(*block.msg);
    const auto& t = f.tank();
    if (w.lower().x() < t.lower().x() || w.lower().y() < t.lower().y() ||
        w.upper().x() > t.upper().x() || w.upper().y() > t.upper().y())
      c.fail(block.line, block.path, "water lies outside fluid.tank");
  }
}

// The field is not set (it is taken from `source` instead).
void absent(const Checker& c, const Section& s, const char* name, const std::string& source) {
  const pb::FieldDescriptor* fd = s.msg->GetDescriptor()->FindFieldByName(name);
  if (s.msg->GetReflection()->HasField(*s.msg, fd))
    c.fail(Checker::line_of(s, fd, -1), s.path + "." + name,
           "is given by " + source + "; leave it out");
}

// A strip: two points or more, l0 / 2 apart or more, as thick as l0 at least, and an outline
// whose faces do not cross (a bend too sharp for the thickness).
void check_strip(const Checker& c, const Section& strip, double l0) {
  c.require(strip, "thickness");
  const auto& s = static_cast<const config::Strip&>(*strip.msg);
  if (s.points_size() < 2)
    c.fail(strip.line, strip.path + ".points",
           std::to_string(s.points_size()) + " points, a mid-line needs at least 2");
  for (int i = 1; i < s.points_size(); ++i) {
    const double d =
        std::hypot(s.points(i).x() - s.points(i - 1).x(), s.points(i).y() - s.points(i - 1).y());
    if (d < 0.5 * l0)
      c.fail(strip.line, strip.path + ".points[" + std::to_string(i) + "]",
             "is closer than fluid.l0 / 2 to the point before it (" + std::to_string(d) + " m)");
  }
  if (s.thickness() < l0)
    c.fail(Checker::line_of(strip, strip.msg->GetDescriptor()->FindFieldByName("thickness"), -1),
           strip.path + ".thickness", "is smaller than fluid.l0");
  if (const auto crossing = geometry::self_intersection(outline_of(s)))
    c.fail(strip.line, strip.path,
           "its faces cross (outline edges " + std::to_string(crossing->first) + " and " +
               std::to_string(crossing->second) + "): a bend too sharp for the thickness");
}

// The supports of a structure move alike (it is solved in their frame).
void supports_move_alike(const Checker& c, const Section& parent,
                         const google::protobuf::RepeatedPtrField<config::Support>& supports) {
  for (int i = 1; i < supports.size(); ++i) {
    const auto &v = supports[i].velocity(), &v0 = supports[0].velocity();
    if (v.x() != v0.x() || v.y() != v0.y()) {
      const Section s = c.element(parent, "supports", i);
      c.fail(s.line, s.path + ".velocity",
             "differs from supports[0]'s: the supports of a structure move alike");
    }
  }
}

// The supports and probes of frames along a strip stand on its mid-line (within half the
// thickness), and the supports move alike.
void check_strip_frames(const Checker& c, const Section& frames, const config::Strip& strip) {
  const auto& f = static_cast<const config::StripFrames&>(*frames.msg);
  if (f.supports_size() == 0)
    c.fail(frames.line, frames.path + ".supports", "at least one is required");
  auto off_line = [&](const config::Vector& at) {
    double d = std::numeric_limits<double>::infinity();
    for (int i = 0; i + 1 < strip.points_size(); ++i) {
      const double ax = strip.points(i).x(), ay = strip.points(i).y();
      const double bx = strip.points(i + 1).x() - ax, by = strip.points(i + 1).y() - ay;
      const double s =
          std::clamp(((at.x() - ax) * bx + (at.y() - ay) * by) / (bx * bx + by * by), 0.0, 1.0);
      d = std::min(d, std::hypot(at.x() - ax - s * bx, at.y() - ay - s * by));
    }
    return d;
  };
  auto on_line = [&](const Section& s, const config::Vector& at) {
    const double d = off_line(at);
    if (d > 0.5 * strip.thickness()) {
      std::ostringstream os;
      os << s.path << ".at = (" << at.x() << ", " << at.y() << "): " << d
         << " m off body.strip's mid-line, more than half its thickness";
      c.fail(s.line, os.str());
    }
  };
  for (int i = 0; i < f.supports_size(); ++i) {
    const Section s = c.element(frames, "supports", i);
    c.child(s, "at", true);
    on_line(s, f.supports(i).at());
  }
  supports_move_alike(c, frames, f.supports());
  for (int i = 0; i < f.probes_size(); ++i) {
    const Section s = c.element(frames, "probes", i);
    c.require(s, "name");
    c.child(s, "at", true);
    on_line(s, f.probes(i).at());
  }
}

// Plane elements of a Gmsh mesh: the body is the mesh's outline (body.polygon on the same file),
// the mesh's size is its own, and the wetted and support groups are there.
void check_gmsh(const Checker& c, const Section& fem, const config::Body* body) {
  const auto& f = static_cast<const config::FemStructure&>(*fem.msg);
  const Section g = c.child(fem, "gmsh", true);
  c.require(fem, "youngs_modulus");
  c.require(fem, "density");
  for (const char* name : {"thickness", "elements", "layers"})
    absent(c, fem, name, fem.path + ".gmsh.file (the mesh)");
  if (f.element() != config::FemStructure::PLANE)
    c.fail(fem.line, fem.path + ".element", "is PLANE for a Gmsh mesh");
  if (f.has_ring() || f.has_beam() || f.has_strip())
    c.fail(fem.line, fem.path, "needs exactly one geometry: gmsh {...} takes the mesh's");
  if (body && !(body->has_polygon() && body->polygon().file() == f.gmsh().file()))
    c.fail(
        g.line, g.path + ".file = \"" + f.gmsh().file() + "\"",
        "the body is the mesh's outline: body { polygon { file: \"" + f.gmsh().file() + "\" } }");
  const SectionMesh mesh = [&] {
    try {
      return read_section_mesh(f.gmsh().file(), g.path + ".file");
    } catch (const UserError& e) {
      c.fail(g.line, e.what());
    }
  }();
  auto group = [&](const std::string& name, const std::string& field) -> const std::vector<int>& {
    const auto it = mesh.groups.find(name);
    if (it == mesh.groups.end() || it->second.empty())
      c.fail(g.line, field + " = \"" + name + "\": no physical group of that name with nodes in " +
                         f.gmsh().file());
    return it->second;
  };
  const std::vector<int>& wetted = group(f.gmsh().wetted(), g.path + ".wetted");
  const std::set<int> on(wetted.begin(), wetted.end());
  for (const int n : mesh.outline)
    if (!on.contains(n)) {
      std::ostringstream os;
      os << g.path << ".wetted = \"" << f.gmsh().wetted()
         << "\": misses the outer boundary's node at (" << mesh.x[n] << ", " << mesh.y[n]
         << "): the fluid wets the whole outline";
      c.fail(g.line, os.str());
    }
  for (int i = 0; i < f.gmsh().supports_size(); ++i) {
    const Section s = c.element(g, "supports", i);
    group(f.gmsh().supports(i).group(), s.path + ".group");
  }
  supports_move_alike(c, g, f.gmsh().supports());
  for (int i = 0; i < f.gmsh().probes_size(); ++i) {
    const Section s = c.element(g, "probes", i);
    c.require(s, "name");
    c.child(s, "at", true);
  }
}

void check_rigid(const Checker& c, const Section& rigid, const config::Case& cfg) {
  const auto& r = static_cast<const config::RigidStructure&>(*rigid.msg);
  if (r.has_density()) {
    for (const char* name : {"mass", "moment_of_inertia"})
      absent(c, rigid, name, rigid.path + ".density and the body's shape");
  } else {
    c.require(rigid, "mass");
    c.require(rigid, "moment_of_inertia");
  }
  if (cfg.has_body() && has_outline(cfg.body())) {
    absent(c, rigid, "surface_nodes", "the fluid's wall particles on the body's outline");
    if (!cfg.has_fluid())
      c.fail(rigid.line, rigid.path, "a body outline's interface nodes need fluid.l0");
  } else {
    c.require(rigid, "surface_nodes");
  }
}

void check_fem(const Checker& c, const Section& fem, const config::Body* body) {
  const bool plate = body && body->has_plate();
  const auto& f = static_cast<const config::FemStructure&>(*fem.msg);
  if (f.has_gmsh()) {
    check_gmsh(c, fem, body);
    return;
  }
  if (body && body->has_polygon())
    c.fail(fem.line, fem.path,
           "takes body.circle (a ring), body.plate (a beam), body.strip (frames) or a Gmsh "
           "mesh (fem.gmsh with body.polygon on the same file); body.polygon alone is rigid "
           "(structure.solver \"structure_rigid\")");
  c.require(fem, "youngs_modulus");
  c.require(fem, "density");
  if (plate)
    absent(c, fem, "thickness", "body.plate.thickness");
  else if (body && body->has_strip())
    absent(c, fem, "thickness", "body.strip.thickness");
  else
    c.require(fem, "thickness");
  c.require(fem, "elements");
  if (f.corotational() && f.element() != config::FemStructure::FRAME)
    c.fail(fem.line, fem.path + ".corotational", "is implemented for FRAME elements only");
  if (f.has_ring() + f.has_beam() + f.has_strip() != 1)
    c.fail(fem.line, fem.path, "needs exactly one geometry: ring {}, beam {...} or strip {...}");
  if (f.has_strip()) {
    if (!body || !body->has_strip())
      c.fail(fem.line, fem.path + ".strip", "needs body.strip for its mid-line");
    if (f.element() != config::FemStructure::FRAME)
      c.fail(fem.line, fem.path + ".strip", "is made of FRAME elements");
    check_strip_frames(c, c.child(fem, "strip", true), body->strip());
    return;
  }
  if (body && body->has_strip())
    c.fail(fem.line, fem.path, "body.strip is coupled to frames: strip { supports {...} }");
  if (f.has_ring()) {
    if (!body || !body->has_circle())
      c.fail(fem.line, fem.path + ".ring", "needs body.circle for its outer radius");
    c.range(fem, "elements", 3, 1e7, true, "must lie in [3, 1e7] (a ring needs 3)");
  } else {
    const Section beam = c.child(fem, "beam", true);
    if (plate) {
      for (const char* name : {"root", "length", "angle"})
        absent(c, beam, name, std::string("body.plate.") + name);
    } else {
      c.child(beam, "root", true);
      c.require(beam, "length");
    }
  }
  if (body && body->has_plate() && !f.has_beam())
    c.fail(fem.line, fem.path, "body.plate is coupled to a beam {}, not a ring");
  if ((f.damping_ratio_1() > 0 || f.damping_ratio_2() > 0) &&
      !(f.damping_frequency_1() > 0 && f.damping_frequency_2() > 0 &&
        f.damping_frequency_1() != f.damping_frequency_2()))
    c.fail(fem.line, fem.path, "damping ratios need two different positive damping frequencies");
}

void check_coupling(const Checker& c, const Section& coupling) {
  c.require(coupling, "max_dt");
  const auto& k = static_cast<const config::Coupling&>(*coupling.msg);
  if (k.scheme() == config::Coupling::IMPLICIT && k.load_relaxation() != 1.0)
    c.fail(Checker::line_of(coupling,
                            coupling.msg->GetDescriptor()->FindFieldByName("load_relaxation"), -1),
           coupling.path + ".load_relaxation",
           "relaxes the EXPLICIT scheme's load; the IMPLICIT scheme relaxes by "
           "coupling.implicit.acceleration");
  if (k.participant_timeout() <= 2 * k.heartbeat_interval())
    c.fail(Checker::line_of(
               coupling, coupling.msg->GetDescriptor()->FindFieldByName("participant_timeout"), -1),
           coupling.path + ".participant_timeout", "must exceed two heartbeat intervals");
  const std::string& e = k.endpoint();
  if (e.rfind("ipc://", 0) != 0 && e.rfind("tcp://", 0) != 0)
    c.fail(
        Checker::line_of(coupling, coupling.msg->GetDescriptor()->FindFieldByName("endpoint"), -1),
        coupling.path + ".endpoint = \"" + e + "\"", "must start with ipc:// or tcp://");
}

bool is_gmsh_file(const std::string& path) {
  auto ends = [&](const char* e) {
    const std::string s(e);
    return path.size() > s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  return ends(".msh") || ends(".geo");
}

// A polygon's points from a Gmsh mesh: its outer boundary, a node kept where it is l0 or more
// from the last one kept or where the boundary turns by more than 15 degrees (a corner), so that
// a mesh finer than the fluid gives an outline the fluid's lattice can follow.
void outline_from_mesh(const std::string& path, const std::string& field, double l0,
                       config::Polygon& p) {
  const SectionMesh mesh = read_section_mesh(path, field);
  const std::vector<int>& loop = mesh.outline;
  const std::size_t n = loop.size();
  auto turn = [&](std::size_t k) {
    const int a = loop[(k + n - 1) % n], b = loop[k], c = loop[(k + 1) % n];
    const double ux = mesh.x[b] - mesh.x[a], uy = mesh.y[b] - mesh.y[a];
    const double vx = mesh.x[c] - mesh.x[b], vy = mesh.y[c] - mesh.y[b];
    return std::fabs(std::atan2(ux * vy - uy * vx, ux * vx + uy * vy));
  };
  std::vector<int> kept;
  auto from_last = [&](int b) {
    return std::hypot(mesh.x[b] - mesh.x[kept.back()], mesh.y[b] - mesh.y[kept.back()]);
  };
  for (std::size_t k = 0; k < n; ++k) {
    const int b = loop[k];
    const bool corner = turn(k) > 15.0 * std::numbers::pi / 180.0;
    if (kept.empty() || from_last(b) >= l0) {
      kept.push_back(b);
    } else if (corner) {
      if (from_last(b) < 0.5 * l0 && kept.size() > 1) kept.pop_back();
      kept.push_back(b);
    }
  }
  while (kept.size() > 3 && std::hypot(mesh.x[kept.back()] - mesh.x[kept.front()],
                                       mesh.y[kept.back()] - mesh.y[kept.front()]) < 0.5 * l0)
    kept.pop_back();
  for (const int b : kept) {
    config::Vector* v = p.add_points();
    v->set_x(mesh.x[b]);
    v->set_y(mesh.y[b]);
  }
}

// A polygon's points from its file: a Gmsh mesh's outline, or a CSV file, one "x, y" a line,
// '#' to the end of a line a comment.
void read_points_file(const Checker& c, const Section& poly, const std::string& case_path,
                      double l0, config::Polygon& p) {
  if (p.points_size() > 0)
    c.fail(poly.line, poly.path + ".file", "is given beside points; give one of them");
  const std::string path = beside_case(case_path, p.file());
  if (is_gmsh_file(path)) {
    try {
      outline_from_mesh(path, poly.path + ".file", l0, p);
    } catch (const UserError& e) {
      c.fail(poly.line, e.what());
    }
    return;
  }
  std::ifstream in(path);
  if (!in) c.fail(poly.line, poly.path + ".file = \"" + p.file() + "\"", "cannot open " + path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double x = 0.0, y = 0.0;
    std::string rest;
    if (!(fields >> x >> y) || (fields >> rest) || !std::isfinite(x) || !std::isfinite(y))
      throw UserError(path + ":" + std::to_string(number) +
                      ": expected two finite numbers \"x, y\", found \"" + line + "\"");
    config::Vector* v = p.add_points();
    v->set_x(x);
    v->set_y(y);
  }
}

// Reads a polygon's file, moves its points by the offset and turns them counter-clockwise;
// refuses fewer than three points, points closer than l0 / 2, and edges that cross.
void resolve_polygon(const Checker& c, const Section& poly, const std::string& case_path, double l0,
                     config::Polygon& p) {
  if (p.has_file()) read_points_file(c, poly, case_path, l0, p);
  const std::string where = p.has_file() ? " (" + p.file() + ")" : std::string();
  if (p.points_size() < 3)
    c.fail(poly.line, poly.path + ".points" + where,
           std::to_string(p.points_size()) + " points, a closed outline needs at least 3");
  for (config::Vector& v : *p.mutable_points()) {
    v.set_x(v.x() + p.offset().x());
    v.set_y(v.y() + p.offset().y());
  }
  geometry::Outline outline;
  for (const config::Vector& v : p.points()) outline.push_back({v.x(), v.y()});
  const int n = p.points_size();
  auto point = [&](int i) {
    std::ostringstream os;
    os << poly.path << ".points[" << i << "]" << where << " = (" << outline[i][0] << ", "
       << outline[i][1] << ")";
    return os.str();
  };
  for (int i = 0; i < n; ++i) {
    const auto& a = outline[i];
    const auto& b = outline[(i + 1) % n];
    if (std::hypot(b[0] - a[0], b[1] - a[1]) < 0.5 * l0)
      c.fail(poly.line, point((i + 1) % n),
             "is closer than fluid.l0 / 2 to the point before it (" +
                 std::to_string(std::hypot(b[0] - a[0], b[1] - a[1])) + " m)");
  }
  if (const auto crossing = geometry::self_intersection(outline))
    c.fail(poly.line, poly.path + where,
           "edges " + std::to_string(crossing->first) + " and " + std::to_string(crossing->second) +
               " cross (edge i runs from points[i] to the next point): the outline must be simple");
  if (geometry::signed_area(outline) < 0.0)
    std::reverse(p.mutable_points()->begin(), p.mutable_points()->end());
}

// The body and the obstacles stand inside the tank (its sides and floor; its top is open) and
// the body clear of the obstacles (a plate may start at one: a clamped gate): checked here, by
// every executable, before any process starts.
void check_geometry(const Checker& c, const Section& root, const config::Case& cfg) {
  const config::Fluid& f = cfg.fluid();
  const config::Rectangle& t = f.tank();
  auto inside = [&](double x, double y) {
    return x >= t.lower().x() && x <= t.upper().x() && y >= t.lower().y();
  };
  auto outline_inside = [&](const geometry::Outline& v) {
    return std::all_of(v.begin(), v.end(), [&](const auto& q) { return inside(q[0], q[1]); });
  };
  const Section fluid = c.child(root, "fluid", true);
  for (int i = 0; i < f.obstacles_size(); ++i) {
    const config::Rectangle& o = f.obstacles(i);
    if (!inside(o.lower().x(), o.lower().y()) || !inside(o.upper().x(), o.upper().y())) {
      const Section block = c.element(fluid, "obstacles", i);
      c.fail(block.line, block.path, "lies outside fluid.tank");
    }
  }
  // Every fixed solid, named, as an outline.
  std::vector<std::pair<std::string, geometry::Outline>> solids;
  for (int i = 0; i < f.obstacles_size(); ++i)
    solids.emplace_back("fluid.obstacles[" + std::to_string(i) + "]", outline_of(f.obstacles(i)));
  for (int i = 0; i < f.obstacle_outlines_size(); ++i) {
    const geometry::Outline v = outline_of(f.obstacle_outlines(i));
    const Section s = c.element(fluid, "obstacle_outlines", i);
    if (!outline_inside(v)) c.fail(s.line, s.path, "lies outside fluid.tank");
    for (const auto& [name, other] : solids)
      if (geometry::overlap(v, other)) c.fail(s.line, s.path, "overlaps " + name);
    solids.emplace_back(s.path, v);
  }
  if (!cfg.has_body()) return;
  const Section body = c.child(root, "body", true);
  if (cfg.body().has_circle()) {
    const Section circle = c.child(body, "circle", true);
    const double x = cfg.body().circle().center().x(), y = cfg.body().circle().center().y();
    const double r = cfg.body().circle().radius();
    if (!inside(x - r, y - r) || !inside(x + r, y - r))
      c.fail(circle.line, circle.path, "reaches outside fluid.tank");
    for (const auto& [name, other] : solids)
      if (geometry::signed_distance(other, {x, y}) < r)
        c.fail(circle.line, circle.path, "overlaps " + name);
    return;
  }
  if (has_outline(cfg.body())) {
    const Section polygon = c.child(body, cfg.body().has_polygon() ? "polygon" : "strip", true);
    const geometry::Outline v = body_outline(cfg.body());
    if (!outline_inside(v)) c.fail(polygon.line, polygon.path, "reaches outside fluid.tank");
    for (const auto& [name, other] : solids)
      if (geometry::overlap(v, other)) c.fail(polygon.line, polygon.path, "overlaps " + name);
    return;
  }
  const Section plate = c.child(body, "plate", true);
  const config::Plate& p = cfg.body().plate();
  // The plate from one l0 past its root to its free end: it may start at an obstacle (a clamped
  // gate), and the tank is convex, so its corners decide whether it lies inside.
  config::Plate clear = p;
  clear.mutable_root()->set_x(p.root().x() + f.l0() * std::cos(p.angle() * std::numbers::pi / 180));
  clear.mutable_root()->set_y(p.root().y() + f.l0() * std::sin(p.angle() * std::numbers::pi / 180));
  clear.set_length(p.length() - f.l0());
  const geometry::Outline v = outline_of(clear);
  if (!outline_inside(v)) c.fail(plate.line, plate.path, "reaches outside fluid.tank");
  for (const auto& [name, other] : solids)
    if (geometry::overlap(v, other)) c.fail(plate.line, plate.path, "overlaps " + name);
}

// The fluid section names a fluid solver and the structure section a structure solver, as far
// as the project's own executables go (another program's role is its own affair).
void check_roles(const Checker& c, const Section& root, const config::Case& cfg) {
  auto is_one_of = [](const std::string& solver, std::initializer_list<const char*> names) {
    const std::string base = solver.substr(solver.find_last_of('/') + 1);
    return std::any_of(names.begin(), names.end(), [&](const char* n) { return base == n; });
  };
  auto refuse = [&](const char* section, const std::string& solver, const char* role) {
    const Section s = c.child(root, section, true);
    c.fail(Checker::line_of(s, s.msg->GetDescriptor()->FindFieldByName("solver"), -1),
           std::string(section) + ".solver = \"" + solver + "\": is not a " + role + " solver");
  };
  if (cfg.has_fluid() &&
      is_one_of(cfg.fluid().solver(), {"structure_fem", "structure_rigid", "coupler"}))
    refuse("fluid", cfg.fluid().solver(), "fluid");
  if (cfg.has_structure() &&
      is_one_of(cfg.structure().solver(), {"fluid_mps", "hydrostatic_fluid", "coupler"}))
    refuse("structure", cfg.structure().solver(), "structure");
}

}  // namespace

config::Case load_case(const std::string& path) {
  // Looked at before it is opened: opening a FIFO blocks until a writer comes, and a device
  // (/dev/zero) reads without end.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw UserError(shortened(path) + ": cannot open case file: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw UserError(shortened(path) + ": not a regular file (" +
                    (S_ISDIR(st.st_mode)                          ? "a folder"
                     : S_ISFIFO(st.st_mode)                       ? "a FIFO"
                     : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                                                                  : "a socket") +
                    "); a case is a text file");
  if (st.st_size > kMaxCaseBytes)
    throw UserError(shortened(path) + ": " + std::to_string(st.st_size) +
                    " bytes, larger than a case file can be (" + std::to_string(kMaxCaseBytes) +
                    " bytes)");
  std::ifstream in(path);
  if (!in) throw UserError(shortened(path) + ": cannot open case file: " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  return parse_case(text.str(), path);
}

config::Case parse_case(const std::string& text, const std::string& path) {
  config::Case cfg;
  pb::TextFormat::ParseInfoTree tree;
  FirstError errors;
  pb::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &cfg))
    throw UserError(path + ":" + (errors.message().empty() ? "1: cannot parse" : errors.message()));

  const Checker c(path);
  const Section root{&cfg, &tree, "", 0};
  c.values_everywhere(root);
  // Polygons first: every later check sees their points, counter-clockwise.
  const double spacing = cfg.has_fluid() ? cfg.fluid().l0() : 0.0;
  if (cfg.has_body() && cfg.body().has_polygon())
    resolve_polygon(c, c.child(c.child(root, "body", true), "polygon", true), path, spacing,
                    *cfg.mutable_body()->mutable_polygon());
  if (cfg.has_body() && cfg.body().has_strip())
    check_strip(c, c.child(c.child(root, "body", true), "strip", true), spacing);
  // A Gmsh mesh is named relative to the case; every executable reads it by the resolved path.
  if (cfg.structure().fem().has_gmsh()) {
    auto* g = cfg.mutable_structure()->mutable_fem()->mutable_gmsh();
    const std::string named = g->file();
    g->set_file(beside_case(path, named));
    if (cfg.has_body() && cfg.body().has_polygon() && cfg.body().polygon().file() == named)
      cfg.mutable_body()->mutable_polygon()->set_file(g->file());
  }
  if (cfg.coupling().has_keys())
    cfg.mutable_coupling()->set_keys(beside_case(path, cfg.coupling().keys()));
  for (int i = 0; i < cfg.fluid().obstacle_outlines_size(); ++i)
    resolve_polygon(c, c.element(c.child(root, "fluid", true), "obstacle_outlines", i), path,
                    spacing, *cfg.mutable_fluid()->mutable_obstacle_outlines(i));
  c.require(root, "name");
  if (cfg.name().size() > 100)
    c.fail(Checker::line_of(root, root.msg->GetDescriptor()->FindFieldByName("name"), -1),
           "name: " + std::to_string(cfg.name().size()) + " characters, at most 100");
  c.require(root, "end_time");
  c.child(root, "gravity", true);
  if (!cfg.has_fluid() && !cfg.has_structure())
    c.fail(1, "a case needs a fluid section, a structure section, or both");
  const bool coupled = cfg.has_structure() && cfg.has_fluid();
  if (cfg.has_fluid()) check_fluid(c, c.child(root, "fluid", true), coupled);
  if (cfg.has_structure()) {
    const Section structure = c.child(root, "structure", true);
    if (cfg.structure().solver() == "structure_rigid" || cfg.structure().has_rigid())
      check_rigid(c, c.child(structure, "rigid", true), cfg);
    if (cfg.structure().solver() == "structure_fem" || cfg.structure().has_fem())
      check_fem(c, c.child(structure, "fem", true), cfg.has_body() ? &cfg.body() : nullptr);
    if (cfg.structure().solver() == "structure_rigid" && cfg.has_body() && cfg.body().has_plate())
      c.fail(structure.line, structure.path + ".solver = \"structure_rigid\"",
             "needs body.circle or body.polygon (a rigid plate is a body.polygon)");
  }
  if (cfg.has_body()) {
    const Section body = c.child(root, "body", true);
    const double l0 = cfg.has_fluid() ? cfg.fluid().l0() : 0.0;
    auto at_least_l0 = [&](const Section& s, const char* name, double v) {
      if (v < l0)
        c.fail(Checker::line_of(s, s.msg->GetDescriptor()->FindFieldByName(name), -1),
               s.path + "." + name, "is smaller than fluid.l0");
    };
    if (cfg.body().has_plate()) {
      const Section plate = c.child(body, "plate", true);
      c.child(plate, "root", true);
      c.require(plate, "length");
      c.require(plate, "thickness");
      at_least_l0(plate, "thickness", cfg.body().plate().thickness());
      at_least_l0(plate, "length", cfg.body().plate().length());
    } else if (cfg.body().has_circle()) {
      const Section circle = c.child(body, "circle", true);
      c.child(circle, "center", true);
      c.require(circle, "radius");
      at_least_l0(circle, "radius", cfg.body().circle().radius());
    } else if (!has_outline(cfg.body())) {
      c.fail(body.line, body.path, "needs a shape: circle, plate, polygon or strip");
    }
    // A transducer sits on the outline: within l0 of it (the wall particles are l0 / 2 inside).
    for (int i = 0; i < cfg.body().pressure_sensors_size(); ++i) {
      const Section sensor = c.element(body, "pressure_sensors", i);
      c.require(sensor, "name");
      c.child(sensor, "at", true);
      const config::Vector& at = cfg.body().pressure_sensors(i).at();
      const double off = std::fabs(body_signed_distance(cfg.body(), at.x(), at.y()));
      if (off > l0) {
        std::ostringstream os;
        os << sensor.path << ".at = (" << at.x() << ", " << at.y() << "): " << off
           << " m from the body's outline, more than fluid.l0";
        c.fail(sensor.line, os.str());
      }
    }
  }
  if (cfg.has_tank_motion()) {
    const Section motion = c.child(root, "tank_motion", true);
    const auto& m = cfg.tank_motion();
    if (m.has_sway()) c.require(c.child(motion, "sway", true), "period");
    if (m.has_heave()) c.require(c.child(motion, "heave", true), "period");
    if (m.has_roll()) c.require(c.child(motion, "roll", true), "period");
  }
  if (coupled) {
    check_coupling(c, c.child(root, "coupling", true));
    c.child(root, "body", true);
  }
  if (cfg.has_fluid() && cfg.fluid().has_tank()) check_geometry(c, root, cfg);
  check_roles(c, root, cfg);
  return cfg;
}

}  // namespace mpsfem
