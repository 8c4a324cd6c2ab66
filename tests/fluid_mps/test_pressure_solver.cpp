// The PPE's linear solve on the matrix it is built for: the Laplacian of Eq. 6 (4.01 l0 radius,
// kernel of Eq. 3) on a square lattice, with p = 0 outside (the free surface's Dirichlet rows).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <string>

#include "fluid_mps/pressure_solver.hpp"

namespace mpsfem::mps {
namespace {

// side x side lattice, spacing 1: -a_ij = w(r_ij), a_ii = sum of w over all neighbours, inside
// or not (the missing ones are the Dirichlet part).
CsrMatrix mps_laplacian(int side) {
  const double re = 4.01;
  const int reach = static_cast<int>(re);
  CsrMatrix a;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      double diag = 0.0;
      const int row = y * side + x;
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const double r = std::hypot(dx, dy);
          if (r == 0.0 || r >= re) continue;
          const float w = static_cast<float>(re / r - 1.0);
          diag += w;
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= side || ny >= side) continue;
          a.col.push_back(ny * side + nx);
          a.val.push_back(-w);
        }
      a.col.push_back(row);
      a.val.push_back(dominant_diagonal(diag));
      // Sort the row by column.
      const std::int64_t begin = a.row.back(), end = static_cast<std::int64_t>(a.col.size());
      for (std::int64_t i = begin + 1; i < end; ++i)
        for (std::int64_t j = i; j > begin && a.col[j - 1] > a.col[j]; --j) {
          std::swap(a.col[j - 1], a.col[j]);
          std::swap(a.val[j - 1], a.val[j]);
        }
      a.row.push_back(end);
    }
  return a;
}

// What the solver takes: each row's diagonal, then its columns above it.
CsrMatrix upper_triangle(const CsrMatrix& a) {
  CsrMatrix u;
  for (std::size_t i = 0; i < a.rows(); ++i) {
    for (std::int64_t k = a.row[i]; k < a.row[i + 1]; ++k)
      if (a.col[k] >= static_cast<std::int32_t>(i)) {
        u.col.push_back(a.col[k]);
        u.val.push_back(a.val[k]);
      }
    u.row.push_back(static_cast<std::int64_t>(u.col.size()));
  }
  return u;
}

std::vector<double> times(const CsrMatrix& a, const std::vector<double>& x) {
  std::vector<double> y(a.rows(), 0.0);
  for (std::size_t i = 0; i < a.rows(); ++i)
    for (std::int64_t k = a.row[i]; k < a.row[i + 1]; ++k) y[i] += a.val[k] * x[a.col[k]];
  return y;
}

// A smooth pressure-like field with a linear part, zero outside the lattice.
std::vector<double> field(int side) {
  std::vector<double> p(static_cast<std::size_t>(side) * side);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      p[y * side + x] = std::sin(M_PI * (x + 1) / (side + 1)) * (side - y) + 0.1 * x;
  return p;
}

SolveStats solve(int side, config::Fluid::Preconditioner kind, double* error) {
  const CsrMatrix a = mps_laplacian(side);
  const std::vector<double> exact = field(side), b = times(a, exact);
  std::vector<double> x(exact.size(), 0.0);
  PressureSolver solver(kind);
  const SolveStats stats = solver.solve(upper_triangle(a), b, x, 1e-10, 5000);
  double e = 0.0, m = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    e = std::max(e, std::fabs(x[i] - exact[i]));
    m = std::max(m, std::fabs(exact[i]));
  }
  *error = e / m;
  return stats;
}

TEST(DominantDiagonal, RoundsUpByLessThanOneUlp) {
  for (double d : {1.0 / 3.0, M_PI * 1e5, 2.0, 7.1e-3, 123456.789}) {
    const float f = dominant_diagonal(d);
    EXPECT_GE(static_cast<double>(f), d);
    EXPECT_LT(static_cast<double>(std::nextafter(f, -std::numeric_limits<float>::infinity())), d);
  }
}

// Each preconditioner's conjugate gradients recover the field whose product gave the source,
// to 1e-6 of its size (residual 1e-10, condition number ~1e3 on 48 x 48), on 1, 2 and 3 threads
// (the product's scatter crosses the threads' blocks of rows; 2,304 rows are above the
// multigrid's 2,000, so its finest Galerkin product and restriction run on the team, in blocks
// of uneven size on 3), with the same iteration count.
TEST(PressureSolver, EveryPreconditionerRecoversTheExactPressure) {
  const int threads = omp_get_max_threads();
  for (auto kind : {config::Fluid::JACOBI, config::Fluid::INCOMPLETE_CHOLESKY,
                    config::Fluid::ALGEBRAIC_MULTIGRID}) {
    int iterations = -1;
    for (int t : {1, 2, 3}) {
      omp_set_num_threads(t);
      double error = 0.0;
      const SolveStats s = solve(48, kind, &error);
      const std::string what =
          config::Fluid::Preconditioner_Name(kind) + " on " + std::to_string(t) + " threads";
      EXPECT_TRUE(s.converged) << what;
      EXPECT_LT(s.residual, 1e-10) << what;
      EXPECT_LT(error, 1e-6) << what;
      if (iterations < 0) iterations = s.iterations;
      EXPECT_NEAR(s.iterations, iterations, 1) << what;
    }
  }
  omp_set_num_threads(threads);
}

// Multigrid's defining property: the iteration count does not grow with the resolution, while
// incomplete Cholesky's grows like the lattice side (here 4x the side: about 2x, at least 1.5x).
// The W-cycle's count does not grow with the number of levels either: no more iterations on
// 320 x 320 (5 levels) than on 40 x 40 (2). Measured 19 / 19 / 19 at sides 40 / 160 / 320 on two
// threads with Jacobi's damping 0.9 and the coarse correction scaled by 2.0 (19 / 18 / 18 with
// 0.6 and 1.6, the defaults until 2026-12-20; the test passes on one thread too); the V-cycle
// took 20 / 19 / 22 and fails it.
TEST(PressureSolver, MultigridIterationsDoNotGrowWithTheResolution) {
  double error = 0.0;
  const int amg_coarse = solve(40, config::Fluid::ALGEBRAIC_MULTIGRID, &error).iterations;
  const int amg_fine = solve(160, config::Fluid::ALGEBRAIC_MULTIGRID, &error).iterations;
  EXPECT_LT(error, 1e-5);
  const int amg_finest = solve(320, config::Fluid::ALGEBRAIC_MULTIGRID, &error).iterations;
  EXPECT_LT(error, 1e-5);
  const int ic_coarse = solve(40, config::Fluid::INCOMPLETE_CHOLESKY, &error).iterations;
  const int ic_fine = solve(160, config::Fluid::INCOMPLETE_CHOLESKY, &error).iterations;
  RecordProperty("multigrid_iterations", std::to_string(amg_coarse) + " / " +
                                             std::to_string(amg_fine) + " / " +
                                             std::to_string(amg_finest));
  EXPECT_LE(amg_fine, amg_coarse) << amg_coarse << " -> " << amg_fine;
  EXPECT_LE(amg_finest, amg_coarse) << amg_coarse << " -> " << amg_finest;
  EXPECT_GE(ic_fine * 2, ic_coarse * 3) << ic_coarse << " -> " << ic_fine;
}

}  // namespace
}  // namespace mpsfem::mps
