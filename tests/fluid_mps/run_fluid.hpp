#pragma once
// Runs a standalone fluid case in-process, for tests that look at the particles themselves.
#include <functional>
#include <string>

#include "common/case_loader.hpp"
#include "common/step_size.hpp"
#include "fluid_mps/solver.hpp"

namespace mpsfem::testing {

inline std::string case_path(const std::string& name) {
  return std::string(MPSFEM_SOURCE_DIR) + "/cases/" + name + ".case";
}

// Steps to end_time (Eq. 20 step sizes), calling after_step after each step.
inline void run_fluid(const config::Case& cfg, mps::Solver& solver,
                      const std::function<void(const mps::Solver&)>& after_step) {
  while (cfg.end_time() - solver.time() > 1e-9 * cfg.end_time()) {
    solver.step(fit_to_end(solver.stable_dt(), cfg.end_time() - solver.time()));
    after_step(solver);
  }
}

}  // namespace mpsfem::testing
