#pragma once
// Closed outlines in the plane (a body's section, an obstacle): the geometry the fluid, the rigid
// body and the case checks share. Vertices are counter-clockwise (the case loader turns a
// clockwise outline), so that an edge's outward normal is its direction turned clockwise.
#include <array>
#include <optional>
#include <utility>
#include <vector>

namespace mpsfem::geometry {

using Point2 = std::array<double, 2>;
using Outline = std::vector<Point2>;

double signed_area(const Outline& v);  // > 0 for counter-clockwise vertices
double perimeter(const Outline& v);
Point2 centroid(const Outline& v);
// The polar second moment of area about the centroid, the integral of r^2 dA (a moment of
// inertia per unit density and depth).
double polar_moment(const Outline& v);
// Distance from p to the outline, negative inside.
double signed_distance(const Outline& v, const Point2& p);
// The first two edges (i, j), edge i from vertex i to i + 1, that cross or touch without being
// neighbours; none for a simple polygon.
std::optional<std::pair<int, int>> self_intersection(const Outline& v);
// Whether two simple outlines share any point (an edge crossing, or one inside the other).
bool overlap(const Outline& a, const Outline& b);

// A layer of particles `depth` inside the outline, `spacing` apart along it: the inward offset of
// every edge, cut at its neighbours' offsets (a mitre at each corner, the lattice's corner
// particle at a right angle), with an edge that the offset shrinks to nothing dropped (a keel
// sharper than the layer is deep). Each kept edge gets round(length / spacing) particles, at least
// one, the first on its starting corner. Points that the offset has carried less than depth -
// spacing / 4 inside (where the solid is thinner than two layers) are left out.
struct Layer {
  std::vector<Point2> points;
  // Per point, the outward area vector of the stretch of outline it stands for (its length the
  // wetted length): the edge's share, and at a corner half of each adjacent edge's and all of a
  // dropped edge's, so that the vectors of a whole layer add up to zero, as the outline's do.
  std::vector<Point2> area_vectors;
};
Layer inner_layer(const Outline& v, double depth, double spacing);

}  // namespace mpsfem::geometry
