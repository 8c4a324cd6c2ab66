#pragma once
// Water-entry measures from the case: the still-water level (top of the highest water block),
// the penetration of the body's lowest point below it, and the force coefficient
// F / (0.5 rho V0^2 B) with V0 the body's initial speed and B its breadth (2R for a cylinder),
// for a cylinder or a body of any outline (a polygon or a strip).
#include <algorithm>
#include <cmath>
#include <limits>

#include "case.pb.h"
#include "common/shapes.hpp"

namespace mpsfem {

struct WaterEntry {
  explicit WaterEntry(const config::Case& cfg) {
    if (!cfg.has_fluid() || !cfg.has_body() || cfg.body().has_plate()) return;
    for (const auto& w : cfg.fluid().water()) level = std::max(level, w.upper().y());
    double breadth = 0.0;
    if (cfg.body().has_circle()) {
      keel_below_centre = cfg.body().circle().radius();
      breadth = 2.0 * keel_below_centre;
    } else {  // the centre of a polygon is its centroid (structure_rigid's reference point)
      const geometry::Outline v = body_outline(cfg.body());
      const auto [lo, hi] = std::minmax_element(
          v.begin(), v.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
      const auto keel = std::min_element(v.begin(), v.end(),
                                         [](const auto& a, const auto& b) { return a[1] < b[1]; });
      keel_below_centre = geometry::centroid(v)[1] - (*keel)[1];
      breadth = (*hi)[0] - (*lo)[0];
    }
    const double v0 =
        std::hypot(cfg.body().initial_velocity().x(), cfg.body().initial_velocity().y());
    dynamic_force = 0.5 * cfg.fluid().density() * v0 * v0 * breadth;
  }
  bool active() const { return dynamic_force > 0.0; }
  double penetration(double lowest_y) const { return level - lowest_y; }
  double coefficient(double force) const { return active() ? force / dynamic_force : 0.0; }

  double level = -std::numeric_limits<double>::infinity();
  double keel_below_centre = 0.0, dynamic_force = 0.0;
};

}  // namespace mpsfem
