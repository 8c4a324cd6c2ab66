#include "common/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mpsfem::geometry {

namespace {

double cross(const Point2& a, const Point2& b) {
  return a[0] * b[1] - a[1] * b[0];
}
Point2 minus(const Point2& a, const Point2& b) {
  return {a[0] - b[0], a[1] - b[1]};
}
double dot(const Point2& a, const Point2& b) {
  return a[0] * b[0] + a[1] * b[1];
}
const Point2& next(const Outline& v, std::size_t i) {
  return v[(i + 1) % v.size()];
}

double segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = minus(b, a), ap = minus(p, a);
  const double len2 = dot(ab, ab);
  const double s = len2 > 0.0 ? std::clamp(dot(ap, ab) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(ap[0] - s * ab[0], ap[1] - s * ab[1]);
}

// Crossing number: whether p lies inside the closed outline.
bool inside(const Outline& v, const Point2& p) {
  bool in = false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2 &a = v[i], &b = next(v, i);
    if ((a[1] > p[1]) != (b[1] > p[1]) &&
        p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]))
      in = !in;
  }
  return in;
}

// Whether segments ab and cd share a point (touching and collinear overlap included).
bool segments_meet(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double d1 = cross(minus(b, a), minus(c, a)), d2 = cross(minus(b, a), minus(d, a));
  const double d3 = cross(minus(d, c), minus(a, c)), d4 = cross(minus(d, c), minus(b, c));
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on = [](const Point2& p, const Point2& q, const Point2& r, double side) {
    return side == 0.0 && std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) &&
           std::min(p[1], q[1]) <= r[1] && r[1] <= std::max(p[1], q[1]);
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

// An edge's outward unit normal (counter-clockwise vertices: the direction turned clockwise) and
// its length.
struct Edge {
  Point2 normal;
  double length;
  double offset;  // the inward offset line: normal . x = offset
};

}  // namespace

double signed_area(const Outline& v) {
  double a = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) a += cross(v[i], next(v, i));
  return 0.5 * a;
}

double perimeter(const Outline& v) {
  double s = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i)
    s += std::hypot(next(v, i)[0] - v[i][0], next(v, i)[1] - v[i][1]);
  return s;
}

Point2 centroid(const Outline& v) {
  Point2 c{};
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double w = cross(v[i], next(v, i));
    for (int d = 0; d < 2; ++d) c[d] += (v[i][d] + next(v, i)[d]) * w;
  }
  const double a = signed_area(v);
  return {c[0] / (6.0 * a), c[1] / (6.0 * a)};
}

double polar_moment(const Outline& v) {
  double j = 0.0;  // about the origin, then moved to the centroid (parallel axes)
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2 &a = v[i], &b = next(v, i);
    j += cross(a, b) *
         (a[0] * a[0] + a[0] * b[0] + b[0] * b[0] + a[1] * a[1] + a[1] * b[1] + b[1] * b[1]);
  }
  const Point2 c = centroid(v);
  return j / 12.0 - signed_area(v) * dot(c, c);
}

double signed_distance(const Outline& v, const Point2& p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i) d = std::min(d, segment_distance(p, v[i], next(v, i)));
  return inside(v, p) ? -d : d;
}

std::optional<std::pair<int, int>> self_intersection(const Outline& v) {
  const int m = static_cast<int>(v.size());
  for (int i = 0; i < m; ++i) {
    // A neighbour that turns straight back along the edge overlaps it.
    const Point2 e = minus(next(v, i), v[i]), f = minus(next(v, i + 1), next(v, i));
    if (cross(e, f) == 0.0 && dot(e, f) < 0.0) return std::pair{i, (i + 1) % m};
    for (int j = i + 2; j < m; ++j) {
      if (i == 0 && j == m - 1) continue;  // neighbours through the closing vertex
      if (segments_meet(v[i], next(v, i), v[j], next(v, j))) return std::pair{i, j};
    }
  }
  return std::nullopt;
}

bool overlap(const Outline& a, const Outline& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (segments_meet(a[i], next(a, i), b[j], next(b, j))) return true;
  return inside(b, a.front()) || inside(a, b.front());
}

Layer inner_layer(const Outline& v, double depth, double spacing) {
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2 e = minus(next(v, i), v[i]);
    const double length = std::hypot(e[0], e[1]);
    const Point2 n = {e[1] / length, -e[0] / length};
    edges.push_back({n, length, dot(n, v[i]) - depth});
  }
  // The corner where edge a's offset meets edge b's (b follows a); parallel neighbours meet
  // on b's offset line at b's start.
  auto corner = [&](const Edge& a, const Edge& b, const Point2& start_of_b) {
    const double det = cross(a.normal, b.normal);
    if (std::fabs(det) < 1e-12)
      return Point2{start_of_b[0] - depth * b.normal[0], start_of_b[1] - depth * b.normal[1]};
    return Point2{(a.offset * b.normal[1] - b.offset * a.normal[1]) / det,
                  (a.normal[0] * b.offset - b.normal[0] * a.offset) / det};
  };
  // Edges still in the layer, with the area vectors of the dropped ones carried to the corner
  // that starts each.
  std::vector<int> kept(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) kept[i] = static_cast<int>(i);
  std::vector<Point2> carried(v.size(), Point2{});
  std::vector<Point2> corners;
  while (true) {
    const std::size_t m = kept.size();
    if (m < 3) return {};
    corners.resize(m);
    for (std::size_t j = 0; j < m; ++j)
      corners[j] = corner(edges[kept[(j + m - 1) % m]], edges[kept[j]], v[kept[j]]);
    std::vector<int> still;
    std::vector<Point2> still_carried;
    Point2 dropped{};
    for (std::size_t j = 0; j < m; ++j) {
      const Edge& e = edges[kept[j]];
      const Point2 along = minus(corners[(j + 1) % m], corners[j]);
      // The offset runs the edge's way (its direction is the normal turned counter-clockwise).
      if (-along[0] * e.normal[1] + along[1] * e.normal[0] > 0.0) {
        still.push_back(kept[j]);
        still_carried.push_back({carried[j][0] + dropped[0], carried[j][1] + dropped[1]});
        dropped = {};
      } else {
        dropped[0] += carried[j][0] + e.length * e.normal[0];
        dropped[1] += carried[j][1] + e.length * e.normal[1];
      }
    }
    if (still.size() == m) break;
    if (!still.empty()) {  // what the last edges dropped belongs to the first kept one's corner
      still_carried.front()[0] += dropped[0];
      still_carried.front()[1] += dropped[1];
    }
    kept = std::move(still);
    carried = std::move(still_carried);
  }
  Layer layer;
  const std::size_t m = kept.size();
  auto per_particle = [&](std::size_t j, int count) {
    const Edge& e = edges[kept[j]];
    return Point2{e.length / count * e.normal[0], e.length / count * e.normal[1]};
  };
  std::vector<int> counts(m);
  for (std::size_t j = 0; j < m; ++j) {
    const Point2 along = minus(corners[(j + 1) % m], corners[j]);
    counts[j] =
        std::max(1, static_cast<int>(std::lround(std::hypot(along[0], along[1]) / spacing)));
  }
  for (std::size_t j = 0; j < m; ++j) {
    const Point2 along = minus(corners[(j + 1) % m], corners[j]);
    const Point2 share = per_particle(j, counts[j]);
    const std::size_t before = (j + m - 1) % m;
    const Point2 share_before = per_particle(before, counts[before]);
    for (int k = 0; k < counts[j]; ++k) {
      const double s = static_cast<double>(k) / counts[j];
      layer.points.push_back({corners[j][0] + s * along[0], corners[j][1] + s * along[1]});
      layer.area_vectors.push_back(
          k > 0 ? share
                : Point2{0.5 * (share[0] + share_before[0]) + carried[j][0],
                         0.5 * (share[1] + share_before[1]) + carried[j][1]});
    }
  }
  // Points the offset put too near the outline (a solid thinner than two layers) leave; their
  // stretch of outline goes to the point before them.
  Layer kept_layer;
  for (std::size_t k = 0; k < layer.points.size(); ++k) {
    if (signed_distance(v, layer.points[k]) <= -(depth - 0.25 * spacing)) {
      kept_layer.points.push_back(layer.points[k]);
      kept_layer.area_vectors.push_back(layer.area_vectors[k]);
    } else if (!kept_layer.points.empty()) {
      for (int d = 0; d < 2; ++d) kept_layer.area_vectors.back()[d] += layer.area_vectors[k][d];
    }
  }
  return kept_layer;
}

}  // namespace mpsfem::geometry
