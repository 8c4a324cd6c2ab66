#include "structure_fem/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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

// An open chain of interface points: segments between neighbours, and per point half of each
// adjacent segment's length and the length-weighted mean of their outward normals. The chain
// runs with the outside on its right: a segment's normal is its direction turned clockwise.
void chain_surface(Mesh& m) {
  const std::size_t count = m.interface.size();
  m.interface_normals.assign(2 * count, 0.0);
  m.interface_areas.assign(count, 0.0);
  auto position = [&](std::size_t p, int d) {
    return (d == 0 ? m.x : m.y)[m.interface[p]] + m.interface_offsets[2 * p + d];
  };
  for (std::size_t s = 0; s + 1 < count; ++s) {
    const double dx = position(s + 1, 0) - position(s, 0), dy = position(s + 1, 1) - position(s, 1);
    const double nx = dy, ny = -dx;  // |n| = segment length
    for (std::size_t p : {s, s + 1}) {
      m.interface_normals[2 * p] += 0.5 * nx;
      m.interface_normals[2 * p + 1] += 0.5 * ny;
      m.interface_areas[p] += 0.5 * std::hypot(dx, dy);
    }
    m.segments.insert(m.segments.end(), {static_cast<unsigned>(s), static_cast<unsigned>(s + 1)});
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

}  // namespace

Mesh build_mesh(const config::Case& cfg) {
  Mesh m;
  const config::FemStructure& f = cfg.structure().fem();
  m.dofs_per_node = f.element() == config::FemStructure::FRAME ? 3 : 2;
  if (f.has_ring())
    ring(cfg, m);
  else
    beam(cfg, m);
  return m;
}

}  // namespace mpsfem::fem
