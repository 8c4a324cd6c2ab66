#pragma once
// Structure-of-arrays particle storage. Index ranges: [0, first_body) tank walls and their
// ghosts, [first_body, first_fluid) body particles (their order is the coupling interface's),
// [first_fluid, size) fluid particles, which are kept in cell order for memory locality.
#include <array>
#include <cstdint>
#include <vector>

namespace mpsfem::mps {

inline constexpr int kDim = 2;

enum class Kind : std::uint8_t {
  Fluid = 0,
  Wall = 1,   // one layer on a solid surface; takes part in the PPE (Section 2.1.6)
  Ghost = 2,  // two layers behind the wall: complete the support; pressure by interpolation
};

struct Particles {
  std::array<std::vector<double>, kDim> r, u;  // position, velocity
  std::vector<double> p;                       // pressure
  std::vector<double> n;                       // particle number density (Eq. 9)
  std::vector<Kind> kind;
  std::vector<std::uint8_t> surface;  // free-surface flag (Eqs. 10-11)
  // Ghosts of a body move with two of its wall particles, a and b: displacement
  // (1 - w) d_a + w d_b, exact for a rigid motion of the segment between them.
  std::vector<std::int32_t> parent_a, parent_b;
  std::vector<double> parent_weight;
  std::size_t first_body = 0, first_fluid = 0;

  std::size_t size() const { return p.size(); }
  // The number of particles: shrinking drops those from index `count` on (fluid, the last range).
  void resize(std::size_t count) {
    for (auto* v : {&r[0], &r[1], &u[0], &u[1], &p, &n, &parent_weight}) v->resize(count);
    for (auto* v : {&parent_a, &parent_b}) v->resize(count);
    kind.resize(count);
    surface.resize(count);
  }
  std::size_t body_count() const { return first_fluid - first_body; }
  void add(Kind k, const std::array<double, kDim>& position, std::int32_t a = -1,
           std::int32_t b = -1, double w = 0.0) {
    for (int d = 0; d < kDim; ++d) {
      r[d].push_back(position[d]);
      u[d].push_back(0.0);
    }
    p.push_back(0.0);
    n.push_back(0.0);
    kind.push_back(k);
    surface.push_back(0);
    parent_a.push_back(a);
    parent_b.push_back(b < 0 ? a : b);
    parent_weight.push_back(w);
  }
};

// The per-particle fields that make up the state, by name, for snapshots and restart files:
// f(name, vector) for position, velocity, pressure and number density.
template <class P, class F>
void for_each_state_field(P& ps, F&& f) {
  f("x", ps.r[0]);
  f("y", ps.r[1]);
  f("u", ps.u[0]);
  f("v", ps.u[1]);
  f("p", ps.p);
  f("n", ps.n);
}

}  // namespace mpsfem::mps
