#include "structure_fem/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/gmsh_mesh.hpp"

namespace mpsfem::fem {

namespace {

void add_point(Mesh& m, int node, double ox, double oy) {
  m.interface.push_back(node);
  m.interface_offsets.insert(m.interface_offsets.end(), {ox, oy});
}

void ring(const config::Case& cfg, Mesh& m) {
  const config::FemStructure& f = cfg.structure().fem();
  const double cx = cfg.body().circle().center().x(), cy = cfg.body().circle().center().y();
  const double outer = cfg.body().circle().radius(), t = f.thickness();
  const int n = f.elements();
  m.thickness = t;
  auto angle = [&](int i) { return 2.0 * std::numbers::pi * i / n; };
  if (f.element() == config::FemStructure::FRAME) {
    const double mean = outer - 0.5 * t;  // frames on the mid-surface, the wetted face t/2 out
    for (int i = 0; i < n; ++i) {
      m.x.push_back(cx + mean * std::cos(angle(i)));
      m.y.push_back(cy + mean * std::sin(angle(i)));
      m.frames.push_back({i, (i + 1) % n});
      add_point(m, i, 0.5 * t * std::cos(angle(i)), 0.5 * t * std::sin(angle(i)));
    }
    m.min_edge = 2.0 * mean * std::sin(std::numbers::pi / n);
  } else {
    const int layers = f.layers();
    for (int k = 0; k <= layers; ++k)
      for (int i = 0; i < n; ++i) {
        const double r = outer - t + t * k / layers;
        m.x.push_back(cx + r * std::cos(angle(i)));
        m.y.push_back(cy + r * std::sin(angle(i)));
      }
    for (int k = 0; k < layers; ++k)
      for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        m.quads.push_back({k * n + i, (k + 1) * n + i, (k + 1) * n + j, k * n + j});
      }
    for (int i = 0; i < n; ++i) add_point(m, layers * n + i, 0.0, 0.0);
    m.min_edge = std::min(t / layers, 2.0 * (outer - t) * std::sin(std::numbers::pi / n));
  }
  for (int i = 0; i < n; ++i) {
    m.interface_normals.insert(m.interface_normals.end(), {std::cos(angle(i)), std::sin(angle(i))});
    m.interface_areas.push_back(2.0 * std::numbers::pi * outer / n);
    m.segments.insert(m.segments.end(),
                      {static_cast<unsigned>(i), static_cast<unsigned>((i + 1) % n)});
  }
  if (n % 4 == 0)
    for (int q = 0; q < 4; ++q) m.diameter_nodes[q] = m.interface[q * n / 4];
}

// The node nearest to a point (a support's, a probe's).
int nearest_node(const Mesh& m, const config::Vector& at) {
  int best = 0;
  for (int n = 1; n < m.nodes(); ++n)
    if (std::hypot(m.x[n] - at.x(), m.y[n] - at.y()) <
        std::hypot(m.x[best] - at.x(), m.y[best] - at.y()))
      best = n;
  return best;
}

// A chain of interface points, open or closed (its last point joined to its first): segments
// between neighbours, and per point half of each adjacent segment's length and the length-
// weighted mean of their outward normals. The chain runs with the outside on its right: a
// segment's normal is its direction turned clockwise.
void chain_surface(Mesh& m, bool closed = false) {
  const std::size_t count = m.interface.size();
  m.interface_normals.assign(2 * count, 0.0);
  m.interface_areas.assign(count, 0.0);
  auto position = [&](std::size_t p, int d) {
    return (d == 0 ? m.x : m.y)[m.interface[p]] + m.interface_offsets[2 * p + d];
  };
  for (std::size_t s = 0; s + (closed ? 0 : 1) < count; ++s) {
    const std::size_t e = (s + 1) % count;
    const double dx = position(e, 0) - position(s, 0), dy = position(e, 1) - position(s, 1);
    const double nx = dy, ny = -dx;  // |n| = segment length
    for (std::size_t p : {s, e}) {
      m.interface_normals[2 * p] += 0.5 * nx;
      m.interface_normals[2 * p + 1] += 0.5 * ny;
      m.interface_areas[p] += 0.5 * std::hypot(dx, dy);
    }
    m.segments.insert(m.segments.end(), {static_cast<unsigned>(s), static_cast<unsigned>(e)});
  }
  for (std::size_t p = 0; p < count; ++p) {
    const double len = std::hypot(m.interface_normals[2 * p], m.interface_normals[2 * p + 1]);
    m.interface_normals[2 * p] /= len;
    m.interface_normals[2 * p + 1] /= len;
  }
}

// The clamped beam; its geometry comes from body.plate when the beam is coupled.
void beam(const config::Case& cfg, Mesh& m) {
  const config::FemStructure& f = cfg.structure().fem();
  const bool plate = cfg.has_body() && cfg.body().has_plate();
  const config::Vector& root = plate ? cfg.body().plate().root() : f.beam().root();
  const double length = plate ? cfg.body().plate().length() : f.beam().length();
  const double a =
      (plate ? cfg.body().plate().angle() : f.beam().angle()) * std::numbers::pi / 180.0;
  const double t = plate ? cfg.body().plate().thickness() : f.thickness();
  m.thickness = t;
  const double ex = std::cos(a), ey = std::sin(a);  // along the beam
  const double nx = -ey, ny = ex;                   // across it
  const int n = f.elements();
  const double h = length / n;
  // The wetted surface runs up face A (offset -t/2 across), across the free end, and back along
  // face B; the clamped end is not wetted.
  if (f.element() == config::FemStructure::FRAME) {
    for (int i = 0; i <= n; ++i) {
      m.x.push_back(root.x() + i * h * ex);
      m.y.push_back(root.y() + i * h * ey);
      if (i < n) m.frames.push_back({i, i + 1});
    }
    for (int i = 0; i <= n; ++i) add_point(m, i, -0.5 * t * nx, -0.5 * t * ny);
    const int across = std::max(1, static_cast<int>(std::lround(t / h)));  // free-end points
    for (int k = 1; k < across; ++k) {
      const double d = -0.5 * t + t * k / across;
      add_point(m, n, d * nx, d * ny);
    }
    for (int i = n; i >= 0; --i) add_point(m, i, 0.5 * t * nx, 0.5 * t * ny);
    m.fixed_dofs = {0, 1, 2};
    m.tip_nodes = {n};
    m.min_edge = h;
  } else {
    const int layers = f.layers();
    for (int i = 0; i <= n; ++i)
      for (int k = 0; k <= layers; ++k) {
        const double s = i * h, d = -0.5 * t + t * k / layers;
        m.x.push_back(root.x() + s * ex + d * nx);
        m.y.push_back(root.y() + s * ey + d * ny);
      }
    auto id = [&](int i, int k) { return i * (layers + 1) + k; };
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < layers; ++k)
        m.quads.push_back({id(i, k), id(i + 1, k), id(i + 1, k + 1), id(i, k + 1)});
    for (int k = 0; k <= layers; ++k)
      m.fixed_dofs.insert(m.fixed_dofs.end(), {2 * id(0, k), 2 * id(0, k) + 1});
    for (int k = 0; k <= layers; ++k) m.tip_nodes.push_back(id(n, k));
    for (int i = 0; i <= n; ++i) add_point(m, id(i, 0), 0.0, 0.0);
    for (int k = 1; k < layers; ++k) add_point(m, id(n, k), 0.0, 0.0);
    for (int i = n; i >= 0; --i) add_point(m, id(i, layers), 0.0, 0.0);
    m.min_edge = std::min(h, t / layers);
  }
  chain_surface(m);  // root to tip along face A (-t/2 across), the outside is on the right
}

// Frames along body.strip's mid-line: fem.elements of them over its length, split among its
// segments by length (one at least), a node at each bend. The wetted surface goes round the
// strip's outline as the fluid sees it (common/shapes.hpp): out along face - (offset -t/2 along
// the mitred normal), across the far end, back along face +, across the near end, closed.
void strip(const config::Case& cfg, Mesh& m) {
  const config::Strip& s = cfg.body().strip();
  const config::FemStructure& f = cfg.structure().fem();
  const double t = s.thickness();
  m.thickness = t;
  const int segments = s.points_size() - 1;
  auto left = [&](int i) {  // unit left normal of segment i
    const double dx = s.points(i + 1).x() - s.points(i).x(),
                 dy = s.points(i + 1).y() - s.points(i).y();
    const double len = std::hypot(dx, dy);
    return std::array<double, 2>{-dy / len, dx / len};
  };
  double total = 0.0;
  for (int i = 0; i < segments; ++i)
    total +=
        std::hypot(s.points(i + 1).x() - s.points(i).x(), s.points(i + 1).y() - s.points(i).y());
  std::vector<std::array<double, 2>> half;  // per node, its offset to face + (mitred at bends)
  m.min_edge = total;
  for (int i = 0; i <= segments; ++i) {
    const auto a = left(std::max(i - 1, 0)), b = left(std::min(i, segments - 1));
    const double w = 0.5 * t / (1.0 + a[0] * b[0] + a[1] * b[1]);
    m.x.push_back(s.points(i).x());
    m.y.push_back(s.points(i).y());
    half.push_back({w * (a[0] + b[0]), w * (a[1] + b[1])});
    if (i == segments) break;
    const double x0 = s.points(i).x(), y0 = s.points(i).y();
    const double dx = s.points(i + 1).x() - x0, dy = s.points(i + 1).y() - y0;
    const int n =
        std::max(1, static_cast<int>(std::lround(f.elements() * std::hypot(dx, dy) / total)));
    m.min_edge = std::min(m.min_edge, std::hypot(dx, dy) / n);
    for (int k = 1; k < n; ++k) {
      m.x.push_back(x0 + dx * k / n);
      m.y.push_back(y0 + dy * k / n);
      half.push_back({0.5 * t * b[0], 0.5 * t * b[1]});
    }
  }
  const int last = m.nodes() - 1;
  for (int n = 0; n < last; ++n) m.frames.push_back({n, n + 1});
  // Points across an end, l0-like spacing: the element length's share of the thickness.
  const int across = std::max(1, static_cast<int>(std::lround(t / m.min_edge)));
  for (int n = 0; n <= last; ++n) add_point(m, n, -half[n][0], -half[n][1]);
  for (int k = 1; k < across; ++k) {
    const double d = -1.0 + 2.0 * k / across;
    add_point(m, last, d * half[last][0], d * half[last][1]);
  }
  for (int n = last; n >= 0; --n) add_point(m, n, half[n][0], half[n][1]);
  for (int k = 1; k < across; ++k) {
    const double d = 1.0 - 2.0 * k / across;
    add_point(m, 0, d * half[0][0], d * half[0][1]);
  }
  chain_surface(m, true);
  for (const config::Support& support : f.strip().supports()) {
    const int n = nearest_node(m, support.at());
    const int fixed = support.kind() == config::Support::CLAMPED ? 3 : 2;
    for (int d = 0; d < fixed; ++d) m.fixed_dofs.push_back(3 * n + d);
  }
  std::sort(m.fixed_dofs.begin(), m.fixed_dofs.end());
  m.fixed_dofs.erase(std::unique(m.fixed_dofs.begin(), m.fixed_dofs.end()), m.fixed_dofs.end());
  for (const config::DisplacementProbe& probe : f.strip().probes()) {
    const int n = nearest_node(m, probe.at());
    const double len = std::hypot(half[n][0], half[n][1]);
    m.probe_nodes.push_back(n);
    m.probe_normals.insert(m.probe_normals.end(), {half[n][0] / len, half[n][1] / len});
  }
}

// Plane elements on a Gmsh mesh (common/gmsh_mesh.hpp): its quadrilaterals, the outer boundary
// as the wetted surface (nodes on the face, counter-clockwise, closed), and both displacements
// of every node of each support's group held.
void gmsh_section(const config::Case& cfg, Mesh& m) {
  const config::GmshMesh& g = cfg.structure().fem().gmsh();
  const SectionMesh section = read_section_mesh(g.file(), "structure.fem.gmsh.file");
  m.x = section.x;
  m.y = section.y;
  m.quads = section.quads;
  for (const int n : section.outline) add_point(m, n, 0.0, 0.0);
  chain_surface(m, true);
  for (const config::Support& support : g.supports())
    for (const int n : section.groups.at(support.group()))
      m.fixed_dofs.insert(m.fixed_dofs.end(), {2 * n, 2 * n + 1});
  std::sort(m.fixed_dofs.begin(), m.fixed_dofs.end());
  m.fixed_dofs.erase(std::unique(m.fixed_dofs.begin(), m.fixed_dofs.end()), m.fixed_dofs.end());
  m.min_edge = std::numeric_limits<double>::infinity();
  for (const auto& q : m.quads)
    for (int c = 0; c < 4; ++c)
      m.min_edge = std::min(
          m.min_edge, std::hypot(m.x[q[(c + 1) % 4]] - m.x[q[c]], m.y[q[(c + 1) % 4]] - m.y[q[c]]));
  for (const config::DisplacementProbe& probe : g.probes()) {
    const int best = nearest_node(m, probe.at());
    const auto on = std::find(m.interface.begin(), m.interface.end(), best);
    const std::size_t p = on - m.interface.begin();
    m.probe_nodes.push_back(best);
    m.probe_normals.insert(m.probe_normals.end(),
                           {on == m.interface.end() ? 0.0 : m.interface_normals[2 * p],
                            on == m.interface.end() ? 0.0 : m.interface_normals[2 * p + 1]});
  }
}

}  // namespace

Mesh build_mesh(const config::Case& cfg) {
  Mesh m;
  const config::FemStructure& f = cfg.structure().fem();
  m.dofs_per_node = f.element() == config::FemStructure::FRAME ? 3 : 2;
  if (f.has_ring())
    ring(cfg, m);
  else if (f.has_gmsh())
    gmsh_section(cfg, m);
  else if (f.has_strip())
    strip(cfg, m);
  else
    beam(cfg, m);
  return m;
}

}  // namespace mpsfem::fem
