#pragma once
// The coupling step from the two solvers' stability limits.
#include <cmath>

#include "case.pb.h"
#include "common/step_size.hpp"

namespace mpsfem::scheme {

struct StepDecision {
  double dt;
  unsigned subcycles;  // structure substeps of dt / subcycles each
};

// MINIMUM is the paper's Eq. 23, dt = min(dt_f, dt_s). SUBCYCLE takes dt from the fluid alone and
// lets the structure (unconditionally stable Newmark) take ceil(dt / dt_s) substeps, so a stiff
// shell does not slow the fluid down. Both are capped by max_dt and fitted to the time left.
inline StepDecision decide_step(double dt_fluid, double dt_structure, double max_dt,
                                double time_left, config::Coupling::TimeStepRule rule) {
  double dt = std::fmin(dt_fluid, max_dt);
  if (rule == config::Coupling::MINIMUM)
    return {fit_to_end(std::fmin(dt, dt_structure), time_left), 1};
  dt = fit_to_end(dt, time_left);
  const double ratio = dt / dt_structure;
  return {dt, ratio > 1.0 ? static_cast<unsigned>(std::ceil(ratio - 1e-9)) : 1u};
}

}  // namespace mpsfem::scheme
