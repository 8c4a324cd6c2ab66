#pragma once
// The case's solids as outlines (common/polygon.hpp), after the case loader has read each
// polygon's file, applied its offset and turned it counter-clockwise.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "case.pb.h"
#include "common/polygon.hpp"

namespace mpsfem {

inline geometry::Outline outline_of(const config::Polygon& p) {
  geometry::Outline v;
  for (const config::Vector& q : p.points()) v.push_back({q.x(), q.y()});
  return v;
}

inline geometry::Outline outline_of(const config::Rectangle& r) {
  return {{r.lower().x(), r.lower().y()},
          {r.upper().x(), r.lower().y()},
          {r.upper().x(), r.upper().y()},
          {r.lower().x(), r.upper().y()}};
}

// A plate's wetted rectangle: root to free end, the thickness across.
inline geometry::Outline outline_of(const config::Plate& p) {
  const double a = p.angle() * std::numbers::pi / 180.0, h = 0.5 * p.thickness();
  const double ux = std::cos(a), uy = std::sin(a), L = p.length();
  const double x = p.root().x(), y = p.root().y();
  return {{x + h * uy, y - h * ux},
          {x + L * ux + h * uy, y + L * uy - h * ux},
          {x + L * ux - h * uy, y + L * uy + h * ux},
          {x - h * uy, y + h * ux}};
}

// A strip's outline: the mid-line offset by -t/2 along each point's normal, out and back at +t/2
// (counter-clockwise: the outside on the right all round). The normal is the left normal of the
// mid-line, mitred at a bend so that both faces keep the thickness.
inline geometry::Outline outline_of(const config::Strip& s) {
  const int n = s.points_size();
  std::vector<geometry::Point2> m(n);  // per point, the mitred normal (times t / 2)
  auto left = [&](int i) {             // of segment i -> i + 1
    const double dx = s.points(i + 1).x() - s.points(i).x(),
                 dy = s.points(i + 1).y() - s.points(i).y();
    const double len = std::hypot(dx, dy);
    return geometry::Point2{-dy / len, dx / len};
  };
  for (int i = 0; i < n; ++i) {
    const geometry::Point2 a = left(std::max(i - 1, 0)), b = left(std::min(i, n - 2));
    const double w = 0.5 * s.thickness() / (1.0 + a[0] * b[0] + a[1] * b[1]);
    m[i] = {w * (a[0] + b[0]), w * (a[1] + b[1])};
  }
  geometry::Outline v;
  for (int i = 0; i < n; ++i) v.push_back({s.points(i).x() - m[i][0], s.points(i).y() - m[i][1]});
  for (int i = n - 1; i >= 0; --i)
    v.push_back({s.points(i).x() + m[i][0], s.points(i).y() + m[i][1]});
  return v;
}

// A body of any outline (a polygon or a strip), as the fluid and a rigid body see it.
inline bool has_outline(const config::Body& b) {
  return b.has_polygon() || b.has_strip();
}
inline geometry::Outline body_outline(const config::Body& b) {
  return b.has_polygon() ? outline_of(b.polygon()) : outline_of(b.strip());
}

// The length of the body's wetted outline.
inline double wetted_length(const config::Body& b) {
  if (b.has_circle()) return 2.0 * std::numbers::pi * b.circle().radius();
  if (b.has_plate()) return 2.0 * (b.plate().length() + b.plate().thickness());
  return geometry::perimeter(body_outline(b));
}

// Distance from (x, y) to the body's outline at t = 0, negative inside.
inline double body_signed_distance(const config::Body& b, double x, double y) {
  if (b.has_circle())
    return std::hypot(x - b.circle().center().x(), y - b.circle().center().y()) -
           b.circle().radius();
  return geometry::signed_distance(b.has_plate() ? outline_of(b.plate()) : body_outline(b), {x, y});
}

}  // namespace mpsfem
