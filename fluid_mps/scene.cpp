#include "fluid_mps/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <unordered_map>

#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/shapes.hpp"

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

// Points binned in square cells, for the layers' searches about a point: whether one lies within a
// cell's size, and the nearest one, found among the cells within `rings` of the point's and exact
// when it lies within (rings - 1) cells (else all points are searched).
class PointGrid {
 public:
  explicit PointGrid(double cell) : cell_(cell) {}
  void add(const Point& p) {
    cells_[key(index(p[0]), index(p[1]))].push_back(points_.size());
    points_.push_back(p);
  }
  bool any_within_cell(const Point& p) const {
    const long long ci = index(p[0]), cj = index(p[1]);
    for (long long i = ci - 1; i <= ci + 1; ++i)
      for (long long j = cj - 1; j <= cj + 1; ++j)
        if (const auto it = cells_.find(key(i, j)); it != cells_.end())
          for (const std::size_t k : it->second)
            if (std::hypot(points_[k][0] - p[0], points_[k][1] - p[1]) < cell_) return true;
    return false;
  }
  // The nearest point's index and distance (-1 and infinity for an empty grid).
  std::pair<std::int64_t, double> nearest(const Point& p, int rings) const {
    std::int64_t best = -1;
    double d_best = std::numeric_limits<double>::infinity();
    auto consider = [&](std::size_t k) {
      const double d = std::hypot(points_[k][0] - p[0], points_[k][1] - p[1]);
      if (d < d_best) d_best = d, best = static_cast<std::int64_t>(k);
    };
    const long long ci = index(p[0]), cj = index(p[1]);
    for (long long i = ci - rings; i <= ci + rings; ++i)
      for (long long j = cj - rings; j <= cj + rings; ++j)
        if (const auto it = cells_.find(key(i, j)); it != cells_.end())
          for (const std::size_t k : it->second) consider(k);
    if (d_best > (rings - 1) * cell_)
      for (std::size_t k = 0; k < points_.size(); ++k) consider(k);
    return {best, d_best};
  }

 private:
  long long index(double x) const { return static_cast<long long>(std::floor(x / cell_)); }
  static std::uint64_t key(long long i, long long j) {
    return (static_cast<std::uint64_t>(i) << 32) ^ (static_cast<std::uint64_t>(j) & 0xffffffffULL);
  }
  double cell_;
  std::vector<Point> points_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

// The three boundary layers of a solid of any outline, (k + 1/2) l0 inside it (polygon.hpp),
// with a ghost that would stand within l0 / 2 of a particle already placed left out (where the
// offsets of a thin solid's two sides meet).
std::array<geometry::Layer, kBoundaryLayers> outline_layers(const geometry::Outline& v, double l0) {
  std::array<geometry::Layer, kBoundaryLayers> layers;
  PointGrid placed(0.5 * l0);
  for (int k = 0; k < kBoundaryLayers; ++k) {
    const geometry::Layer all = geometry::inner_layer(v, (k + 0.5) * l0, l0);
    for (std::size_t i = 0; i < all.points.size(); ++i) {
      const Point& x = all.points[i];
      if (k > 0 && placed.any_within_cell(x)) continue;  // crowded
      layers[k].points.push_back(x);
      layers[k].area_vectors.push_back(all.area_vectors[i]);
      placed.add(x);
    }
  }
  return layers;
}

// A fixed solid of any outline: its wall layer and two ghost layers.
void add_outline_obstacle(const geometry::Outline& v, double l0, Particles& ps) {
  const auto layers = outline_layers(v, l0);
  for (int k = 0; k < kBoundaryLayers; ++k)
    for (const Point& x : layers[k].points) ps.add(k == 0 ? Kind::Wall : Kind::Ghost, x);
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

  // A polygon's layers (outline_layers): the wall particles in order around the outline, each
  // with the area vector of its stretch; a ghost follows its nearest wall particle.
  void polygon(const geometry::Outline& v, double l0) {
    const auto layers = outline_layers(v, l0);
    const std::size_t first = ps.size();
    const auto m = static_cast<std::int32_t>(layers[0].points.size());
    for (std::int32_t i = 0; i < m; ++i) {
      const auto& a = layers[0].area_vectors[i];
      const double area = std::hypot(a[0], a[1]);
      wall(layers[0].points[i], {a[0] / area, a[1] / area}, area, 0.5 * l0);
      scene.interface_neighbors.insert(scene.interface_neighbors.end(),
                                       {(i + m - 1) % m, (i + 1) % m});
    }
    PointGrid walls(l0);
    for (const Point& x : layers[0].points) walls.add(x);
    for (int k = 1; k < kBoundaryLayers; ++k)
      for (const Point& x : layers[k].points)
        ps.add(Kind::Ghost, x, static_cast<std::int32_t>(first + walls.nearest(x, 4).first));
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
  if (!b.has_plate()) return body_signed_distance(b, x[0], x[1]);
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

// A solid's outline with its bounding box, for carving the water: the exact distance is taken only
// for lattice points within the margin of the box.
struct Carving {
  geometry::Outline outline;
  Point lo{}, hi{};
  explicit Carving(geometry::Outline v) : outline(std::move(v)) {
    for (int d = 0; d < kDim; ++d) {
      const auto [a, b] =
          std::minmax_element(outline.begin(), outline.end(),
                              [d](const auto& p, const auto& q) { return p[d] < q[d]; });
      lo[d] = (*a)[d];
      hi[d] = (*b)[d];
    }
  }
  bool carves(const Point& x, double margin) const {
    for (int d = 0; d < kDim; ++d)
      if (x[d] < lo[d] - margin || x[d] > hi[d] + margin) return false;
    return geometry::signed_distance(outline, x) < margin;
  }
};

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
  for (const config::Polygon& o : f.obstacle_outlines())
    boundary += geometry::perimeter(outline_of(o)) / l0;
  if (cfg.has_body()) boundary += wetted_length(cfg.body()) / l0;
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
  std::vector<Carving> outlines;
  for (const config::Polygon& o : f.obstacle_outlines()) {
    outlines.emplace_back(outline_of(o));
    add_outline_obstacle(outlines.back().outline, l0, ps);
  }
  ps.first_body = ps.size();

  const bool has_body = cfg.has_body();
  const std::optional<Carving> body_carving = has_body && has_outline(cfg.body())
                                                  ? std::optional<Carving>(body_outline(cfg.body()))
                                                  : std::nullopt;
  if (has_body) {
    BodyBuilder builder{scene, ps};
    if (cfg.body().has_plate())
      builder.plate(cfg.body().plate(), l0);
    else if (body_carving)
      builder.polygon(body_carving->outline, l0);
    else
      builder.circle(cfg.body().circle(), l0);
    const auto& t = f.tank();
    for (std::size_t i = ps.first_body; i < ps.size(); ++i)
      if (ps.r[0][i] < t.lower().x() || ps.r[0][i] > t.upper().x() || ps.r[1][i] < t.lower().y())
        throw UserError(case_file + ": body." +
                        (cfg.body().has_plate()     ? "plate"
                         : cfg.body().has_polygon() ? "polygon"
                         : cfg.body().has_strip()   ? "strip"
                                                    : "circle") +
                        " leaves fluid.tank (at " + std::to_string(ps.r[0][i]) + ", " +
                        std::to_string(ps.r[1][i]) + ")");
  }
  ps.first_fluid = ps.size();

  // Water on each block's own lattice, carved around solids so that the first fluid layer sits
  // about l0 from their wall layer; a point half an l0 from a solid's particle boundary is in
  // place, and the margin keeps round-off from carving it. Along an outline's edges, at any
  // angle to the lattice, the water's first row lies anywhere from the margin to the margin + l0
  // off the face: a quarter l0 takes the still water's number density there to 0.71-1.09 n0,
  // where half an l0 leaves particles at 0.65 n0 (tests/fluid_mps/test_outline.cpp).
  const double margin = (0.5 - 1e-6) * l0, outline_margin = 0.25 * l0;
  auto in_solid = [&](const Point& x) {
    if (body_carving ? body_carving->carves(x, outline_margin)
                     : has_body && body_distance(cfg.body(), l0, x) < margin)
      return true;
    for (const config::Rectangle& o : f.obstacles())
      if (obstacle_distance(o, l0, x) < margin) return true;
    for (const Carving& o : outlines)
      if (o.carves(x, outline_margin)) return true;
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
