#include "fluid_mps/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "common/interrupt.hpp"

namespace mpsfem::mps {

namespace {

constexpr int kBoundaryLayers = 3;  // one wall layer, two ghost layers

using Point = std::array<double, kDim>;

// Lattice points outside the tank's inner faces (sides and floor; the top is open), layer k
// at (k + 1/2) l0 from the face: k = 0 wall, k = 1, 2 ghosts.
void add_tank(const config::Rectangle& tank, double l0, Scene& scene) {
  Particles& ps = scene.particles;
  const double x0 = tank.lower().x(), y0 = tank.lower().y();
  const double x1 = tank.upper().x(), y1 = tank.upper().y();
  const int nx = static_cast<int>(std::lround((x1 - x0) / l0));
  const int ny = static_cast<int>(std::lround((y1 - y0) / l0));
  scene.tank_lower = {x0, y0};
  scene.tank_upper = {x0 + nx * l0, y0 + ny * l0};
  for (int j = -kBoundaryLayers; j < ny; ++j)
    for (int i = -kBoundaryLayers; i < nx + kBoundaryLayers; ++i) {
      const int layer = std::max({-1 - i, i - nx, -1 - j});  // max-norm distance in layers
      if (layer < 0) continue;
      ps.add(layer == 0 ? Kind::Wall : Kind::Ghost, {x0 + (i + 0.5) * l0, y0 + (j + 0.5) * l0});
    }
}

// Lattice points across a solid's side: its length over l0, rounded, and at least `minimum`.
// The points sit l0 apart about the side's centre, so that the fluid meets a wall layer and
// ghost layers spaced as on the tank's lattice; the solid's particles then span count * l0,
// the true size to the nearest l0.
int count(double length, double l0, int minimum) {
  return std::max(minimum, static_cast<int>(std::lround(length / l0)));
}
double lattice_offset(int i, int count, double l0) {
  return (i - 0.5 * (count - 1)) * l0;
}

// A fixed block on an l0 lattice about its centre: the outermost ring is wall, the next two
// rings ghosts.
void add_obstacle(const config::Rectangle& block, double l0, Particles& ps) {
  const double cx = 0.5 * (block.lower().x() + block.upper().x());
  const double cy = 0.5 * (block.lower().y() + block.upper().y());
  const int nx = count(block.upper().x() - block.lower().x(), l0, 1);
  const int ny = count(block.upper().y() - block.lower().y(), l0, 1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int layer = std::min({i, j, nx - 1 - i, ny - 1 - j});
      if (layer >= kBoundaryLayers) continue;
      ps.add(layer == 0 ? Kind::Wall : Kind::Ghost,
             {cx + lattice_offset(i, nx, l0), cy + lattice_offset(j, ny, l0)});
    }
}

// Signed distance to a rectangle (negative inside), for carving the water around solids.
double box_distance(double s, double d, double half_s, double half_d) {
  const double qs = std::fabs(s) - half_s, qd = std::fabs(d) - half_d;
  return std::hypot(std::max(qs, 0.0), std::max(qd, 0.0)) + std::min(std::max(qs, qd), 0.0);
}

// The body's wetted surface as interface particles, and its ghosts.
struct BodyBuilder {
  Scene& scene;
  Particles& ps;

  void wall(const Point& x, const Point& normal, double area, double depth) {
    ps.add(Kind::Wall, x);
    scene.interface_reference.insert(scene.interface_reference.end(), x.begin(), x.end());
    scene.interface_normals.insert(scene.interface_normals.end(), normal.begin(), normal.end());
    scene.interface_areas.push_back(area);
    scene.interface_depths.push_back(depth);
    ++scene.interface_count;
  }

  // Rings at (k + 1/2) l0 inside the wetted surface; ghosts follow the nearest wall particle.
  void circle(const config::Circle& c, double l0) {
    const double cx = c.center().x(), cy = c.center().y(), radius = c.radius();
    const std::size_t first = ps.size();
    std::size_t walls = 0;
    for (int k = 0; k < kBoundaryLayers; ++k) {
      const double rk = radius - (k + 0.5) * l0;
      if (rk <= 0.0) break;
      const int m = count(2.0 * std::numbers::pi * rk, l0, 3);
      if (k == 0) {
        walls = m;
        for (int i = 0; i < m; ++i)
          scene.interface_neighbors.insert(scene.interface_neighbors.end(),
                                           {(i + m - 1) % m, (i + 1) % m});
      }
      for (int i = 0; i < m; ++i) {
        const double phi = 2.0 * std::numbers::pi * (i + 0.5) / m;
        const Point x = {cx + rk * std::cos(phi), cy + rk * std::sin(phi)};
        if (k == 0) {
          wall(x, {std::cos(phi), std::sin(phi)}, 2.0 * std::numbers::pi * radius / m, 0.5 * l0);
          continue;
        }
        const auto nearest = std::lround(phi / (2.0 * std::numbers::pi) * walls - 0.5);
        ps.add(Kind::Ghost, x, static_cast<std::int32_t>(first + (nearest + walls) % walls));
      }
    }
  }

  // n_s points along the plate (its length split evenly) by n_t across (l0 apart about the
  // mid-line): the two faces and the free end are wall (in order: face A root to tip, the free
  // end, face B tip to root), the rest ghosts that follow the two face particles of their row.
  void plate(const config::Plate& p, double l0) {
    const double a = p.angle() * std::numbers::pi / 180.0, L = p.length();
    const Point e = {std::cos(a), std::sin(a)}, across = {-e[1], e[0]};
    const int ns = count(L, l0, 1), nt = count(p.thickness(), l0, 2);
    const double hs = L / ns, ht = p.thickness() / nt;  // wetted length per particle
    auto at = [&](int j, int c) {
      const double s = (j + 0.5) * hs, d = lattice_offset(c, nt, l0);
      return Point{p.root().x() + s * e[0] + d * across[0],
                   p.root().y() + s * e[1] + d * across[1]};
    };
    std::vector<std::int32_t> index(static_cast<std::size_t>(ns) * nt, -1);
    auto add_wall = [&](int j, int c) {
      // Area vector: the face's share, plus the free end's for the row at the tip; and the way
      // from the particle out to its face (and to the free end).
      Point n{}, out{};
      if (c == 0 || c == nt - 1) {
        const double face = c == 0 ? -0.5 * p.thickness() : 0.5 * p.thickness();
        for (int d = 0; d < kDim; ++d) {
          n[d] += (c == 0 ? -1.0 : 1.0) * across[d] * hs;
          out[d] += (face - lattice_offset(c, nt, l0)) * across[d];
        }
      }
      if (j == ns - 1)
        for (int d = 0; d < kDim; ++d) {
          n[d] += e[d] * ht;
          out[d] += 0.5 * hs * e[d];
        }
      const double area = std::hypot(n[0], n[1]);
      index[j * nt + c] = static_cast<std::int32_t>(ps.size());
      wall(at(j, c), {n[0] / area, n[1] / area}, area, (n[0] * out[0] + n[1] * out[1]) / area);
    };
    for (int j = 0; j < ns; ++j) add_wall(j, 0);
    for (int c = 1; c < nt; ++c) add_wall(ns - 1, c);
    for (int j = ns - 2; j >= 0; --j) add_wall(j, nt - 1);
    const auto walls = static_cast<std::int32_t>(scene.interface_count);
    for (std::int32_t k = 0; k < walls; ++k)
      scene.interface_neighbors.insert(scene.interface_neighbors.end(),
                                       {std::max(k - 1, 0), std::min(k + 1, walls - 1)});
    for (int j = 0; j + 1 < ns; ++j)
      for (int c = 1; c + 1 < nt; ++c)
        ps.add(Kind::Ghost, at(j, c), index[j * nt], index[j * nt + nt - 1],
               static_cast<double>(c) / (nt - 1));
  }
};

// Signed distance from x to the body's solid as its particles represent it (negative inside).
double body_distance(const config::Body& b, double l0, const Point& x) {
  if (b.has_circle())
    return std::hypot(x[0] - b.circle().center().x(), x[1] - b.circle().center().y()) -
           b.circle().radius();
  const config::Plate& p = b.plate();
  const double a = p.angle() * std::numbers::pi / 180.0;
  const double dx = x[0] - p.root().x(), dy = x[1] - p.root().y();
  const double s = dx * std::cos(a) + dy * std::sin(a), d = -dx * std::sin(a) + dy * std::cos(a);
  return box_distance(s - 0.5 * p.length(), d, 0.5 * p.length(),
                      0.5 * count(p.thickness(), l0, 2) * l0);
}

double obstacle_distance(const config::Rectangle& o, double l0, const Point& x) {
  const double cx = 0.5 * (o.lower().x() + o.upper().x()),
               cy = 0.5 * (o.lower().y() + o.upper().y());
  return box_distance(x[0] - cx, x[1] - cy, 0.5 * count(o.upper().x() - o.lower().x(), l0, 1) * l0,
                      0.5 * count(o.upper().y() - o.lower().y(), l0, 1) * l0);
}

}  // namespace

double estimated_particles(const config::Case& cfg) {
  const config::Fluid& f = cfg.fluid();
  const double l0 = f.l0();
  auto width = [](const config::Rectangle& r) { return r.upper().x() - r.lower().x(); };
  auto height = [](const config::Rectangle& r) { return r.upper().y() - r.lower().y(); };
  double count = 0.0;
  for (const config::Rectangle& w : f.water()) count += width(w) / l0 * (height(w) / l0);
  // Three layers along the tank's sides and floor, and around each solid.
  double boundary = (width(f.tank()) + 2.0 * height(f.tank())) / l0 + 2.0 * kBoundaryLayers;
  for (const config::Rectangle& o : f.obstacles()) boundary += 2.0 * (width(o) + height(o)) / l0;
  if (cfg.has_body())
    boundary += cfg.body().has_circle()
                    ? 2.0 * std::numbers::pi * cfg.body().circle().radius() / l0
                    : 2.0 * (cfg.body().plate().length() + cfg.body().plate().thickness()) / l0;
  return count + kBoundaryLayers * boundary;
}

Scene build_scene(const config::Case& cfg, const std::string& case_file) {
  const config::Fluid& f = cfg.fluid();
  const double l0 = f.l0();
  Scene scene;
  Particles& ps = scene.particles;
  add_tank(f.tank(), l0, scene);
  scene.first_closed = ps.size();
  for (const config::Rectangle& block : f.obstacles()) add_obstacle(block, l0, ps);
  ps.first_body = ps.size();

  const bool has_body = cfg.has_body();
  if (has_body) {
    BodyBuilder builder{scene, ps};
    if (cfg.body().has_plate())
      builder.plate(cfg.body().plate(), l0);
    else
      builder.circle(cfg.body().circle(), l0);
    const auto& t = f.tank();
    for (std::size_t i = ps.first_body; i < ps.size(); ++i)
      if (ps.r[0][i] < t.lower().x() || ps.r[0][i] > t.upper().x() || ps.r[1][i] < t.lower().y())
        throw UserError(case_file + ": body." + (cfg.body().has_plate() ? "plate" : "circle") +
                        " leaves fluid.tank (at " + std::to_string(ps.r[0][i]) + ", " +
                        std::to_string(ps.r[1][i]) + ")");
  }
  ps.first_fluid = ps.size();

  // Water on each block's own lattice, carved around solids so that the first fluid layer sits
  // about l0 from their wall layer; a point half an l0 from a solid's particle boundary is in
  // place, and the margin keeps round-off from carving it.
  const double margin = (0.5 - 1e-6) * l0;
  auto in_solid = [&](const Point& x) {
    if (has_body && body_distance(cfg.body(), l0, x) < margin) return true;
    for (const config::Rectangle& o : f.obstacles())
      if (obstacle_distance(o, l0, x) < margin) return true;
    return false;
  };
  for (const config::Rectangle& w : f.water()) {
    const int nx = static_cast<int>(std::lround((w.upper().x() - w.lower().x()) / l0));
    const int ny = static_cast<int>(std::lround((w.upper().y() - w.lower().y()) / l0));
    for (int j = 0; j < ny; ++j) {
      throw_if_interrupted();  // a large scene takes a while: Ctrl-C ends it here too
      for (int i = 0; i < nx; ++i) {
        const Point x = {w.lower().x() + (i + 0.5) * l0, w.lower().y() + (j + 0.5) * l0};
        if (!in_solid(x)) ps.add(Kind::Fluid, x);
      }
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
