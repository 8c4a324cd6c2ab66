// Whole-run cost of the MPS fluid: a case run to its end with the solver's own step rule (Eq.
// 20), as a user waits for it, where bench_mps times the gentle start. One size per process, so
// that the peak memory is this size's. Prints one row: fluid particles, threads, steps, wall
// microseconds per particle per step, the phases (they add up to the step), mean and largest
// PPE iteration count, and the peak resident memory per fluid particle; then, on stderr, the
// same cost by tenth of the run, to show where it departs from the start.
// Usage: bench_mps_run [CASE] [FLUID_PARTICLES] [END_TIME] [OVERRIDES]
//   (default: cases/dam_break.case at its own l0, to the case's end_time; the dam break to
//   T = t sqrt(2g/L) = 3 of Koshizuka & Oka is END_TIME 0.2589; OVERRIDES, case fields in the
//   case file's text format, e.g. 'fluid { gradient_form: PAIR_SUM_ABOVE_MINIMUM }')
#include <google/protobuf/text_format.h>
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "common/case_loader.hpp"
#include "common/clock.hpp"
#include "common/step_size.hpp"
#include "fluid_mps/solver.hpp"

using namespace mpsfem;

namespace {

int run(int argc, char** argv) {
  const std::string file =
      argc > 1 ? argv[1] : std::string(MPSFEM_SOURCE_DIR) + "/cases/dam_break.case";
  config::Case cfg = load_case(file);
  if (argc > 2) {
    double area = 0.0;
    for (const config::Rectangle& w : cfg.fluid().water())
      area += (w.upper().x() - w.lower().x()) * (w.upper().y() - w.lower().y());
    cfg.mutable_fluid()->set_l0(std::sqrt(area / std::atof(argv[2])));
  }
  const double end = argc > 3 ? std::atof(argv[3]) : cfg.end_time();
  if (argc > 4 && !google::protobuf::TextFormat::MergeFromString(argv[4], &cfg)) {
    std::fprintf(stderr, "bench_mps_run: cannot read the overrides '%s'\n", argv[4]);
    return 1;
  }
  mps::Solver solver(cfg, mps::build_scene(cfg, file));
  const double fluid =
      static_cast<double>(solver.particles().size() - solver.particles().first_fluid);
  mps::StepTimes sum, window;
  double wall = 0.0, window_wall = 0.0, iterations = 0.0, window_iterations = 0.0;
  int most = 0;
  unsigned long window_steps = 0;
  int tenth = 1;
  std::fprintf(stderr,
               "| t (s) | steps | dt (s) | us/particle/step | neighbours | PPE assembly | PPE "
               "set-up | PPE solve | PPE iterations | neighbours per particle |\n");
  std::fprintf(stderr, "|---|---|---|---|---|---|---|---|---|---|\n");
  while (solver.time() < end * (1.0 - 1e-9)) {
    const double dt = fit_to_end(solver.stable_dt(), end - solver.time());  // as fluid_mps steps
    const double start = wall_seconds();
    solver.step(dt);
    const double spent = wall_seconds() - start;
    wall += spent;
    window_wall += spent;
    sum += solver.times();
    window += solver.times();
    iterations += solver.ppe_stats().iterations;
    window_iterations += solver.ppe_stats().iterations;
    most = std::max(most, solver.ppe_stats().iterations);
    ++window_steps;
    if (solver.time() >= end * tenth / 10.0 * (1.0 - 1e-9)) {
      const double w = 1e6 / (fluid * static_cast<double>(window_steps));
      const double listed = static_cast<double>(solver.neighbors().total());
      std::fprintf(stderr,
                   "| %.4f | %lu | %.2e | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f | %.1f |\n",
                   solver.time(), window_steps, dt, window_wall * w, window.neighbors * w,
                   window.assembly * w, window.setup * w, window.solve * w,
                   window_iterations / static_cast<double>(window_steps),
                   listed / static_cast<double>(solver.particles().size()));
      window = {};
      window_wall = window_iterations = 0.0;
      window_steps = 0;
      ++tenth;
    }
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double steps = static_cast<double>(solver.steps());
  const double per = 1e6 / (fluid * steps);
  std::printf(
      "| %.0f | %d | %lu | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f / %d | "
      "%.0f |\n",
      fluid, omp_get_max_threads(), solver.steps(), wall * per, sum.neighbors * per,
      sum.surface * per, sum.assembly * per, sum.setup * per, sum.solve * per, sum.reorder * per,
      sum.rest * per, iterations / steps, most,
      1024.0 * static_cast<double>(usage.ru_maxrss) / fluid);
  return 0;
}

}  // namespace

// A failed run (a particle leaving the tank, a PPE that does not converge) is one line and exit 1.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_mps_run: %s\n", e.what());
    return 1;
  }
}
