#include "structure_fem/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mpsfem::fem {

namespace {

void ring(const config::Case& cfg, Mesh& m) {
  const config::FemStructure& f = cfg.structure().fem();
  const double cx = cfg.body().circle().center().x(), cy = cfg.body().circle().center().y();
  const double outer = cfg.body().circle().radius(), t = f.thickness();
  const int n = f.elements();
  const double wetted = 2.0 * std::numbers::pi * outer / n;
  auto angle = [&](int i) { return 2.0 * std::numbers::pi * i / n; };
  if (f.element() == config::FemStructure::FRAME) {
    const double mean = outer - 0.5 * t;  // frames on the mid-surface
    for (int i = 0; i < n; ++i) {
      m.x.push_back(cx + mean * std::cos(angle(i)));
      m.y.push_back(cy + mean * std::sin(angle(i)));
      m.frames.push_back({i, (i + 1) % n});
      m.interface.push_back(i);
    }
    m.wetted_per_length = outer / mean;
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
    for (int i = 0; i < n; ++i) m.interface.push_back(layers * n + i);
    m.min_edge = std::min(t / layers, 2.0 * (outer - t) * std::sin(std::numbers::pi / n));
  }
  for (int i = 0; i < n; ++i) {
    m.interface_normals.insert(m.interface_normals.end(), {std::cos(angle(i)), std::sin(angle(i))});
    m.interface_areas.push_back(wetted);
    m.segments.insert(m.segments.end(),
                      {static_cast<unsigned>(i), static_cast<unsigned>((i + 1) % n)});
  }
  if (n % 4 == 0)
    for (int q = 0; q < 4; ++q) m.diameter_nodes[q] = m.interface[q * n / 4];
}

void beam(const config::Case& cfg, Mesh& m) {
  const config::FemStructure& f = cfg.structure().fem();
  const config::Beam& b = f.beam();
  const double a = b.angle() * std::numbers::pi / 180.0;
  const double ex = std::cos(a), ey = std::sin(a);  // along the beam
  const double nx = -ey, ny = ex;                   // across it
  const int n = f.elements();
  const double h = b.length() / n;
  if (f.element() == config::FemStructure::FRAME) {
    for (int i = 0; i <= n; ++i) {
      m.x.push_back(b.root().x() + i * h * ex);
      m.y.push_back(b.root().y() + i * h * ey);
      if (i < n) m.frames.push_back({i, i + 1});
    }
    m.fixed_dofs = {0, 1, 2};
    m.tip_nodes = {n};
    m.min_edge = h;
  } else {
    const int layers = f.layers();
    const double t = f.thickness();
    for (int i = 0; i <= n; ++i)
      for (int k = 0; k <= layers; ++k) {
        const double s = i * h, d = -0.5 * t + t * k / layers;
        m.x.push_back(b.root().x() + s * ex + d * nx);
        m.y.push_back(b.root().y() + s * ey + d * ny);
      }
    auto id = [&](int i, int k) { return i * (layers + 1) + k; };
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < layers; ++k)
        m.quads.push_back({id(i, k), id(i + 1, k), id(i + 1, k + 1), id(i, k + 1)});
    for (int k = 0; k <= layers; ++k)
      m.fixed_dofs.insert(m.fixed_dofs.end(), {2 * id(0, k), 2 * id(0, k) + 1});
    for (int k = 0; k <= layers; ++k) m.tip_nodes.push_back(id(n, k));
    m.min_edge = std::min(h, t / layers);
  }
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
