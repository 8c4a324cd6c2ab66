#include "common/case_loader.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "common/error.hpp"
#include "common/schema_range.hpp"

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

void check_rigid(const Checker& c, const Section& rigid) {
  c.require(rigid, "mass");
  c.require(rigid, "moment_of_inertia");
  c.require(rigid, "surface_nodes");
}

// The field is not set (it is taken from `source` instead).
void absent(const Checker& c, const Section& s, const char* name, const std::string& source) {
  const pb::FieldDescriptor* fd = s.msg->GetDescriptor()->FindFieldByName(name);
  if (s.msg->GetReflection()->HasField(*s.msg, fd))
    c.fail(Checker::line_of(s, fd, -1), s.path + "." + name,
           "is given by " + source + "; leave it out");
}

void check_fem(const Checker& c, const Section& fem, const config::Body* body) {
  const bool plate = body && body->has_plate();
  c.require(fem, "youngs_modulus");
  c.require(fem, "density");
  if (plate)
    absent(c, fem, "thickness", "body.plate.thickness");
  else
    c.require(fem, "thickness");
  c.require(fem, "elements");
  const auto& f = static_cast<const config::FemStructure&>(*fem.msg);
  if (f.corotational() && f.element() != config::FemStructure::FRAME)
    c.fail(fem.line, fem.path + ".corotational", "is implemented for FRAME elements only");
  if (f.has_ring() == f.has_beam())
    c.fail(fem.line, fem.path, "needs exactly one geometry: ring {} or beam {...}");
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

// The body and the obstacles stand inside the tank (its sides and floor; its top is open) and
// the body clear of the obstacles (a plate may start at one: a clamped gate): checked here, by
// every executable, before any process starts.
void check_geometry(const Checker& c, const Section& root, const config::Case& cfg) {
  const config::Fluid& f = cfg.fluid();
  const config::Rectangle& t = f.tank();
  auto inside = [&](double x, double y) {
    return x >= t.lower().x() && x <= t.upper().x() && y >= t.lower().y();
  };
  const Section fluid = c.child(root, "fluid", true);
  for (int i = 0; i < f.obstacles_size(); ++i) {
    const config::Rectangle& o = f.obstacles(i);
    if (!inside(o.lower().x(), o.lower().y()) || !inside(o.upper().x(), o.upper().y())) {
      const Section block = c.element(fluid, "obstacles", i);
      c.fail(block.line, block.path, "lies outside fluid.tank");
    }
  }
  if (!cfg.has_body()) return;
  const Section body = c.child(root, "body", true);
  if (cfg.body().has_circle()) {
    const Section circle = c.child(body, "circle", true);
    const double x = cfg.body().circle().center().x(), y = cfg.body().circle().center().y();
    const double r = cfg.body().circle().radius();
    if (!inside(x - r, y - r) || !inside(x + r, y - r))
      c.fail(circle.line, circle.path, "reaches outside fluid.tank");
    for (int i = 0; i < f.obstacles_size(); ++i) {
      const config::Rectangle& o = f.obstacles(i);
      const double dx = std::max({o.lower().x() - x, 0.0, x - o.upper().x()});
      const double dy = std::max({o.lower().y() - y, 0.0, y - o.upper().y()});
      if (std::hypot(dx, dy) < r)
        c.fail(circle.line, circle.path, "overlaps fluid.obstacles[" + std::to_string(i) + "]");
    }
    return;
  }
  const Section plate = c.child(body, "plate", true);
  const config::Plate& p = cfg.body().plate();
  const double a = p.angle() * std::numbers::pi / 180.0, h = 0.5 * p.thickness();
  const double ux = std::cos(a), uy = std::sin(a);
  // The plate from one l0 past its root to its free end is a rectangle; the tank is convex, so
  // its four corners decide whether it lies inside.
  std::array<std::array<double, 2>, 4> corner;
  int k = 0;
  for (const double s : {f.l0(), p.length()})
    for (const double side : {-h, h})
      corner[k++] = {p.root().x() + s * ux - side * uy, p.root().y() + s * uy + side * ux};
  if (!std::all_of(corner.begin(), corner.end(), [&](const auto& q) { return inside(q[0], q[1]); }))
    c.fail(plate.line, plate.path, "reaches outside fluid.tank");
  // Two convex polygons overlap unless one of their edge normals separates them.
  auto separated = [&](const config::Rectangle& o, double nx, double ny) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& q : corner) {
      lo = std::min(lo, q[0] * nx + q[1] * ny);
      hi = std::max(hi, q[0] * nx + q[1] * ny);
    }
    double olo = std::numeric_limits<double>::infinity(), ohi = -olo;
    for (const double x : {o.lower().x(), o.upper().x()})
      for (const double y : {o.lower().y(), o.upper().y()}) {
        olo = std::min(olo, x * nx + y * ny);
        ohi = std::max(ohi, x * nx + y * ny);
      }
    return hi <= olo || ohi <= lo;
  };
  for (int i = 0; i < f.obstacles_size(); ++i) {
    const config::Rectangle& o = f.obstacles(i);
    if (!separated(o, 1, 0) && !separated(o, 0, 1) && !separated(o, ux, uy) &&
        !separated(o, -uy, ux))
      c.fail(plate.line, plate.path, "overlaps fluid.obstacles[" + std::to_string(i) + "]");
  }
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
  std::ifstream in(path);
  if (!in) throw UserError(path + ": cannot open case file");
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
      check_rigid(c, c.child(structure, "rigid", true));
    if (cfg.structure().solver() == "structure_fem" || cfg.structure().has_fem())
      check_fem(c, c.child(structure, "fem", true), cfg.has_body() ? &cfg.body() : nullptr);
    if (cfg.structure().solver() == "structure_rigid" && cfg.has_body() && !cfg.body().has_circle())
      c.fail(structure.line, structure.path + ".solver = \"structure_rigid\"",
             "needs body.circle (a rigid plate is not implemented)");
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
    } else {
      const Section circle = c.child(body, "circle", true);
      c.child(circle, "center", true);
      c.require(circle, "radius");
      at_least_l0(circle, "radius", cfg.body().circle().radius());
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
