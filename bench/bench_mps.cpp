// MPS cost per particle and step on the dam break of Koshizuka & Oka, at about 5k, 20k and 80k
// fluid particles, with 1 and 2 OpenMP threads: microseconds per particle per step, split into
// neighbour search, PPE assembly, PPE solve and the rest, and the PPE iteration count.
// Usage: bench_mps [CASE] [STEPS] [PRECONDITIONER]
//   (default: cases/dam_break.case, 40 measured steps, the case's fluid.ppe_preconditioner)
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/case_loader.hpp"
#include "common/clock.hpp"
#include "fluid_mps/solver.hpp"

using namespace mpsfem;

int main(int argc, char** argv) {
  const std::string file =
      argc > 1 ? argv[1] : std::string(MPSFEM_SOURCE_DIR) + "/cases/dam_break.case";
  const int measured = argc > 2 ? std::atoi(argv[2]) : 40;
  config::Case base = load_case(file);
  if (argc > 3) {
    config::Fluid::Preconditioner p;
    if (!config::Fluid::Preconditioner_Parse(argv[3], &p)) {
      std::fprintf(stderr, "bench_mps: unknown preconditioner %s\n", argv[3]);
      return 1;
    }
    base.mutable_fluid()->set_ppe_preconditioner(p);
  }
  std::printf("preconditioner: %s\n\n",
              config::Fluid::Preconditioner_Name(base.fluid().ppe_preconditioner()).c_str());
  const double area = (base.fluid().water(0).upper().x() - base.fluid().water(0).lower().x()) *
                      (base.fluid().water(0).upper().y() - base.fluid().water(0).lower().y());
  std::printf(
      "| fluid particles | threads | us/particle/step | neighbours | PPE assembly | PPE solve | "
      "rest | PPE iterations |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  const char* sizes = std::getenv("BENCH_MPS_SIZES");  // e.g. "80000" for one size
  std::vector<double> targets = {5000.0, 20000.0, 80000.0};
  if (sizes) targets = {std::atof(sizes)};
  for (double target : targets) {
    config::Case cfg = base;
    cfg.mutable_fluid()->set_l0(std::sqrt(area / target));
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      mps::Solver solver(cfg, mps::build_scene(cfg, file));
      const double fluid =
          static_cast<double>(solver.particles().size() - solver.particles().first_fluid);
      // Warm-up: the column starts to fall and the pressure field forms.
      for (int s = 0; s < 20; ++s) solver.step(solver.stable_dt());
      mps::StepTimes sum;
      double iterations = 0.0, wall = 0.0;
      for (int s = 0; s < measured; ++s) {
        const double start = mpsfem::wall_seconds();
        solver.step(solver.stable_dt());
        wall += mpsfem::wall_seconds() - start;
        const mps::StepTimes& t = solver.times();
        sum += t;
        iterations += solver.ppe_stats().iterations;
      }
      const double per = 1e6 / (fluid * measured);
      std::printf("| %.0f | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %.0f |\n", fluid, threads,
                  wall * per, sum.neighbors * per, sum.assembly * per,
                  (sum.setup + sum.solve) * per, (sum.surface + sum.reorder + sum.rest) * per,
                  iterations / measured);
      std::fflush(stdout);
    }
  }
  return 0;
}
