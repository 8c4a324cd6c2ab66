#pragma once
// The particle interaction models of Section 2.1.3 at one particle i, over the step's neighbour
// list; each operator has its own radius re and filters the list on distance.
#include <Eigen/Dense>
#include <array>
#include <cmath>

#include "common/kernel.hpp"
#include "fluid_mps/neighbors.hpp"

namespace mpsfem::mps {

using Vec = std::array<double, kDim>;

// Calls visit(j, dx, r, w) for each neighbour j of i with r < re; dx = r_j - r_i, w = W(r).
template <class Visit>
inline void for_each_within(const Particles& ps, const NeighborList& nl, std::size_t i, double re,
                            Visit&& visit) {
  for (const std::int32_t* jp = nl.begin(i); jp != nl.end(i); ++jp) {
    Vec dx;
    double r2 = 0.0;
    for (int d = 0; d < kDim; ++d) {
      dx[d] = ps.r[d][*jp] - ps.r[d][i];
      r2 += dx[d] * dx[d];
    }
    if (r2 >= re * re) continue;
    const double r = std::sqrt(r2);
    visit(*jp, dx, r, kernel_weight(r, re));
  }
}

// Eq. 9, and the asymmetry vector of Eq. 11 (same radius).
inline double number_density(const Particles& ps, const NeighborList& nl, std::size_t i, double re,
                             double n0, Vec& asymmetry) {
  double n = 0.0;
  asymmetry = {};
  for_each_within(ps, nl, i, re, [&](std::int32_t, const Vec& dx, double r, double w) {
    n += w;
    for (int d = 0; d < kDim; ++d) asymmetry[d] += dx[d] / r * w;
  });
  for (int d = 0; d < kDim; ++d) asymmetry[d] *= kDim / n0;
  return n;
}

// Eq. 4 as D/n0 sum (f_j + base) r_ij / r^2 W: base = f_i is the paper's pair sum; base = -min f
// of the support is Koshizuka & Oka's form.
template <class Field>
inline Vec gradient(const Particles& ps, const NeighborList& nl, std::size_t i, double re,
                    double n0, Field&& f, double base) {
  Vec g{};
  for_each_within(ps, nl, i, re, [&](std::int32_t j, const Vec& dx, double r, double w) {
    const double s = (f(j) + base) / (r * r) * w;
    for (int d = 0; d < kDim; ++d) g[d] += s * dx[d];
  });
  for (int d = 0; d < kDim; ++d) g[d] *= kDim / n0;
  return g;
}

// The inverse of Khayyer & Gotoh's (2011) corrective matrix, D/n0 sum W r_ij (x) r_ij / r^2, which
// is the identity on the full lattice.
inline Eigen::Matrix<double, kDim, kDim> moment_matrix(const Particles& ps, const NeighborList& nl,
                                                       std::size_t i, double re, double n0) {
  Eigen::Matrix<double, kDim, kDim> m = Eigen::Matrix<double, kDim, kDim>::Zero();
  for_each_within(ps, nl, i, re, [&](std::int32_t, const Vec& dx, double r, double w) {
    const Eigen::Map<const Eigen::Matrix<double, kDim, 1>> e(dx.data());
    m += (w / (r * r)) * e * e.transpose();
  });
  return (kDim / n0) * m;
}

// Eq. 5 for the velocity field.
inline double velocity_divergence(const Particles& ps, const NeighborList& nl, std::size_t i,
                                  double re, double n0) {
  double div = 0.0;
  for_each_within(ps, nl, i, re, [&](std::int32_t j, const Vec& dx, double r, double w) {
    double du_dx = 0.0;
    for (int d = 0; d < kDim; ++d) du_dx += (ps.u[d][j] - ps.u[d][i]) * dx[d];
    div += du_dx / (r * r) * w;
  });
  return kDim / n0 * div;
}

// The velocity divergence from the rate of the number density, after Khayyer & Gotoh 2009's
// higher-order source: Dn_i/Dt = sum W'(r) (r_ij . u_ij) / r is the time derivative of Eq. 9
// itself, so that the source and the density it corrects are one operator; scaled by
// -D / rate_norm (rate_norm = sum -W'(r) r on the lattice) so that a linear field's divergence
// is exact there, as Eq. 5's is (unscaled, -Dn/Dt / n0 is 1.34 times it at re = 2.1 l0).
inline double number_density_rate_divergence(const Particles& ps, const NeighborList& nl,
                                             std::size_t i, double re, double rate_norm) {
  double rate = 0.0;
  for_each_within(ps, nl, i, re, [&](std::int32_t j, const Vec& dx, double r, double) {
    double du_dx = 0.0;
    for (int d = 0; d < kDim; ++d) du_dx += (ps.u[d][j] - ps.u[d][i]) * dx[d];
    rate += kernel_slope(r, re) * du_dx / r;
  });
  return -kDim * rate / rate_norm;
}

// Xu, Stansby & Laurence 2009's shifting direction sum (rbar / r)^2 (r_i - r_j) / r over the
// support (rbar: the mean neighbour distance): zero on a regular lattice, pointing away from
// crowded neighbours (a particle moved off its site is pushed back). rbar^2 is common to every
// term, so one pass gathers it, the sum and Eq. 11's asymmetry vector (the shift's surface test).
inline Vec shifting_direction(const Particles& ps, const NeighborList& nl, std::size_t i, double re,
                              double n0, Vec& asymmetry) {
  double r_sum = 0.0;
  int count = 0;
  Vec R{};
  asymmetry = {};
  for_each_within(ps, nl, i, re, [&](std::int32_t, const Vec& dx, double r, double w) {
    r_sum += r;
    ++count;
    const double r3 = r * r * r;
    for (int d = 0; d < kDim; ++d) {
      R[d] -= dx[d] / r3;  // dx = r_j - r_i
      asymmetry[d] += dx[d] / r * w;
    }
  });
  for (int d = 0; d < kDim; ++d) asymmetry[d] *= kDim / n0;
  if (count == 0) return R;
  const double rbar = r_sum / count;
  for (int d = 0; d < kDim; ++d) R[d] *= rbar * rbar;
  return R;
}

// Eq. 6: 2D / (n0 lambda) sum (f_j - f_i) W, for a field of M components (f returns them as an
// array), all in one pass over the neighbours.
template <std::size_t M, class Field>
inline std::array<double, M> laplacian(const Particles& ps, const NeighborList& nl, std::size_t i,
                                       double re, double n0, double lambda, Field&& f) {
  std::array<double, M> s{};
  const std::array<double, M> fi = f(static_cast<std::int32_t>(i));
  for_each_within(ps, nl, i, re, [&](std::int32_t j, const Vec&, double, double w) {
    const std::array<double, M> fj = f(j);
    for (std::size_t c = 0; c < M; ++c) s[c] += (fj[c] - fi[c]) * w;
  });
  for (double& c : s) c *= 2.0 * kDim / (n0 * lambda);
  return s;
}

}  // namespace mpsfem::mps
