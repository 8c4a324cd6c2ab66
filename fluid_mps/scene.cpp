#include "fluid_mps/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace mpsfem::mps {

namespace {

constexpr int kBoundaryLayers = 3;  // one wall layer, two ghost layers

// Lattice points outside the tank's inner faces (sides and floor; the top is open), layer k
// at (k + 1/2) l0 from the face: k = 0 wall, k = 1, 2 ghosts.
void add_tank(const config::Rectangle& tank, double l0, Particles& ps) {
  const double x0 = tank.lower().x(), y0 = tank.lower().y();
  const double x1 = tank.upper().x(), y1 = tank.upper().y();
  const int nx = static_cast<int>(std::lround((x1 - x0) / l0));
  const int ny = static_cast<int>(std::lround((y1 - y0) / l0));
  for (int j = -kBoundaryLayers; j < ny; ++j)
    for (int i = -kBoundaryLayers; i < nx + kBoundaryLayers; ++i) {
      const int layer = std::max({-1 - i, i - nx, -1 - j});  // max-norm distance in layers
      if (layer < 0) continue;
      ps.add(layer == 0 ? Kind::Wall : Kind::Ghost, {x0 + (i + 0.5) * l0, y0 + (j + 0.5) * l0});
    }
}

}  // namespace

Scene build_scene(const config::Case& cfg, const std::string& case_file) {
  const config::Fluid& f = cfg.fluid();
  const double l0 = f.l0();
  Scene scene;
  Particles& ps = scene.particles;
  add_tank(f.tank(), l0, ps);
  ps.first_body = ps.size();

  const bool has_body = cfg.has_body();
  const double cx = cfg.body().circle().center().x(), cy = cfg.body().circle().center().y();
  const double radius = cfg.body().circle().radius();
  if (has_body) {
    const auto& t = f.tank();
    if (cx - radius < t.lower().x() || cx + radius > t.upper().x() || cy - radius < t.lower().y())
      throw UserError(case_file + ": body.circle (centre " + std::to_string(cx) + ", " +
                      std::to_string(cy) + ", radius " + std::to_string(radius) +
                      ") leaves fluid.tank");
    // Rings at (k + 1/2) l0 inside the wetted surface; ghosts follow the nearest wall particle.
    std::size_t wall_count = 0;
    for (int k = 0; k < kBoundaryLayers; ++k) {
      const double rk = radius - (k + 0.5) * l0;
      if (rk <= 0.0) break;
      const int m = std::max(3, static_cast<int>(std::lround(2.0 * std::numbers::pi * rk / l0)));
      if (k == 0) wall_count = m;
      for (int i = 0; i < m; ++i) {
        const double phi = 2.0 * std::numbers::pi * (i + 0.5) / m;
        const int parent =
            static_cast<int>(std::lround(phi / (2.0 * std::numbers::pi) * wall_count - 0.5));
        ps.add(
            k == 0 ? Kind::Wall : Kind::Ghost, {cx + rk * std::cos(phi), cy + rk * std::sin(phi)},
            k == 0 ? -1
                   : static_cast<std::int32_t>(ps.first_body + (parent + wall_count) % wall_count));
        if (k != 0) continue;
        scene.interface_reference.insert(scene.interface_reference.end(),
                                         {ps.r[0].back(), ps.r[1].back()});
        scene.interface_normals.insert(scene.interface_normals.end(),
                                       {std::cos(phi), std::sin(phi)});
        scene.interface_areas.push_back(2.0 * std::numbers::pi * radius / m);
      }
    }
    scene.interface_count = wall_count;
  }
  ps.first_fluid = ps.size();

  // Water on each block's own lattice, carved around the body so that the first fluid layer
  // sits l0 from the body's wall layer.
  for (const config::Rectangle& w : f.water()) {
    const int nx = static_cast<int>(std::lround((w.upper().x() - w.lower().x()) / l0));
    const int ny = static_cast<int>(std::lround((w.upper().y() - w.lower().y()) / l0));
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = w.lower().x() + (i + 0.5) * l0, y = w.lower().y() + (j + 0.5) * l0;
        if (has_body && std::hypot(x - cx, y - cy) < radius + 0.5 * l0) continue;
        ps.add(Kind::Fluid, {x, y});
      }
  }
  if (ps.size() == ps.first_fluid)
    throw UserError(case_file + ": fluid.water holds no particle at fluid.l0");

  for (int d = 0; d < kDim; ++d) {
    scene.lower[d] = *std::min_element(ps.r[d].begin(), ps.r[d].end());
    scene.upper[d] = *std::max_element(ps.r[d].begin(), ps.r[d].end());
  }
  // Room for splashes above the tank walls.
  scene.upper[1] += 0.5 * (scene.upper[1] - scene.lower[1]);
  return scene;
}

}  // namespace mpsfem::mps
