// Cost of one Newmark step of structure_fem for rings of 100, 1,000 and 10,000 frame elements:
// linear (effective stiffness factorized once and reused) and co-rotational (Newton iterations,
// a tangent factorization each).
#include <benchmark/benchmark.h>

#include "structure_fem/newmark.hpp"

namespace {

using namespace mpsfem;

config::Case ring(int elements, bool corotational) {
  config::Case c;
  auto* f = c.mutable_structure()->mutable_fem();
  f->set_youngs_modulus(1e9);
  f->set_poisson_ratio(0.34);
  f->set_density(7000);
  f->set_thickness(0.002);
  f->set_elements(elements);
  f->set_corotational(corotational);
  f->mutable_ring();
  c.mutable_gravity()->set_y(-9.81);
  c.mutable_body()->mutable_circle()->set_radius(0.055);
  c.mutable_body()->mutable_circle()->mutable_center();
  return c;
}

void newmark_step(benchmark::State& state, bool corotational) {
  const config::Case c = ring(static_cast<int>(state.range(0)), corotational);
  const fem::Model model(c);
  fem::Newmark nm(model);
  // A slam-like load: pressure on the lower half, applied as nodal forces.
  Eigen::VectorXd load = model.gravity_load();
  for (int n = 0; n < model.mesh().nodes(); ++n)
    if (model.mesh().y[n] < 0) load[3 * n + 1] += 1e3 / model.mesh().nodes();
  nm.step(1e-5, load);
  for (auto _ : state) {
    nm.step(1e-5, load);
    benchmark::DoNotOptimize(nm.acceleration());
  }
}

void BM_Linear(benchmark::State& s) {
  newmark_step(s, false);
}
void BM_Corotational(benchmark::State& s) {
  newmark_step(s, true);
}

BENCHMARK(BM_Linear)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Corotational)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
