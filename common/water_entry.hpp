#pragma once
// Water-entry measures from the case: the still-water level (top of the highest water block),
// the penetration of the body's lowest point below it, and the force coefficient
// F / (0.5 rho V0^2 2R) with V0 the body's initial speed.
#include <algorithm>
#include <cmath>
#include <limits>

#include "case.pb.h"

namespace mpsfem {

struct WaterEntry {
  explicit WaterEntry(const config::Case& cfg) {
    if (!cfg.has_fluid() || !cfg.has_body() || !cfg.body().has_circle()) return;
    for (const auto& w : cfg.fluid().water()) level = std::max(level, w.upper().y());
    radius = cfg.body().circle().radius();
    const double v0 =
        std::hypot(cfg.body().initial_velocity().x(), cfg.body().initial_velocity().y());
    dynamic_force = 0.5 * cfg.fluid().density() * v0 * v0 * 2.0 * radius;
  }
  bool active() const { return dynamic_force > 0.0; }
  double penetration(double lowest_y) const { return level - lowest_y; }
  double coefficient(double force) const { return active() ? force / dynamic_force : 0.0; }

  double level = -std::numeric_limits<double>::infinity();
  double radius = 0.0, dynamic_force = 0.0;
};

}  // namespace mpsfem
