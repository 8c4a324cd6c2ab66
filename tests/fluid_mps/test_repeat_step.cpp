// The implicit coupling's rollback in the fluid: a step repeated from its start with the same
// body motion gives the same bits (particles, their cell order, the neighbour lists, time and
// step count), whatever motion was tried in between; at the two threads this test runs on.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "tests/fluid_mps/run_fluid.hpp"

namespace {

using namespace mpsfem;

// Everything repeat_step() must give back, as bytes.
std::vector<char> state_bytes(const mps::Solver& s) {
  std::vector<char> bytes;
  auto add = [&](const auto& v) {
    const char* p = reinterpret_cast<const char*>(v.data());
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(v[0]));
  };
  for_each_state_field(s.particles(), [&](const char*, const std::vector<double>& v) { add(v); });
  add(s.particles().surface);
  const double clock[] = {s.time(), static_cast<double>(s.steps())};
  add(std::vector<double>(clock, clock + 2));
  return bytes;
}

TEST(RepeatStep, GivesTheSameBitsWhateverWasTriedInBetween) {
  EXPECT_EQ(omp_get_max_threads(), 2);  // as ctest runs it (OMP_NUM_THREADS=2)
  const std::string file = mpsfem::testing::case_path("elastic_gate_coarse");
  const config::Case cfg = load_case(file);
  mps::Solver s(cfg, mps::build_scene(cfg, file));
  s.set_repeatable(true);
  const std::size_t n = s.scene().interface_count;
  std::vector<double> d(2 * n, 0.0), v(2 * n, 0.0);
  // The gate's face pushed downstream at 0.2 m/s, or at `speed` in the step under test.
  auto step = [&](double speed) {
    const double dt = 2e-4;
    for (std::size_t k = 0; k < n; ++k) {
      v[2 * k] = speed;
      d[2 * k] = 0.2 * s.time() + speed * dt;
    }
    s.set_body_motion(d, v, dt);  // the implicit scheme's end-of-step state
    s.step(dt);
  };
  // The step under test starts at step 10: drain and cell-order sort happen in it.
  while (s.steps() < 10) step(0.2);
  ASSERT_EQ(cfg.fluid().reorder_every(), 10);
  step(0.2);
  const std::vector<char> first = state_bytes(s);
  std::vector<std::int64_t> offsets, offsets_again;
  std::vector<std::int32_t> indices, indices_again;
  s.neighbors().compact(offsets, indices);
  s.repeat_step();
  step(1.5);  // another motion tried in between
  EXPECT_NE(state_bytes(s), first);
  s.repeat_step();
  step(0.2);
  EXPECT_EQ(state_bytes(s), first);
  s.neighbors().compact(offsets_again, indices_again);
  EXPECT_EQ(offsets_again, offsets);
  EXPECT_EQ(indices_again, indices);
  // The next step from the repeated one is the same as from the first: the lists and order
  // it starts from were given back too.
  step(0.2);
  const std::vector<char> next = state_bytes(s);
  s.repeat_step();
  step(0.2);
  EXPECT_EQ(state_bytes(s), next);
}

}  // namespace
