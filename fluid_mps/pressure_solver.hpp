#pragma once
// The pressure Poisson equation's linear solve: a symmetric positive definite matrix given by
// its upper triangle in compressed rows (each row's diagonal first, then its columns above the
// diagonal, ascending), preconditioned conjugate gradients with algebraic multigrid, incomplete
// Cholesky IC(0) or Jacobi, warm-started from the previous pressure.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "case.pb.h"

namespace mpsfem::mps {
class Amg;
}

namespace mpsfem::mps {

// Coefficients in single precision: once the matrix outgrows the cache the products that dominate
// the solve are bound by memory traffic, and kernel weights need no more than 7 digits. Vectors
// and sums stay in double.
struct CsrMatrix {
  std::vector<std::int64_t> row{0};
  std::vector<std::int32_t> col;
  std::vector<float> val;
  std::size_t rows() const { return row.size() - 1; }
  void clear() {
    row.assign(1, 0);
    col.clear();
    val.clear();
  }
};

// A diagonal entry rounded up to single precision, so that a row assembled as a weakly
// diagonally dominant one (a_ii >= sum |a_ij| over the stored off-diagonals) stays so, and the
// matrix symmetric positive definite.
inline float dominant_diagonal(double d) {
  const float f = static_cast<float>(d);
  return f < d ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

struct SolveStats {
  int iterations = 0;
  double residual = 0.0;  // ||b - A x|| / ||b||
  bool converged = false;
  double setup_seconds = 0.0;  // wall time of the preconditioner's set-up
};

class PressureSolver {
 public:
  explicit PressureSolver(config::Fluid::Preconditioner kind);
  ~PressureSolver();
  // Solves A x = b from the initial guess in x, A given by its upper triangle.
  SolveStats solve(const CsrMatrix& upper, const std::vector<double>& b, std::vector<double>& x,
                   double tolerance, int max_iterations);

 private:
  void factorize();
  void precondition(std::vector<double>& r, std::vector<double>& z);      // r comes back unchanged
  double multiply(const std::vector<double>& x, std::vector<double>& y);  // y = A x; x . y

  config::Fluid::Preconditioner kind_;
  const CsrMatrix* upper_ = nullptr;  // the matrix of the current solve
  // IC(0) in its ILU(0) form: unit lower L and upper U = D L^T on A's whole pattern.
  CsrMatrix lu_;
  std::vector<std::int64_t> diagonal_;  // position of each row's diagonal in lu_
  std::vector<std::int32_t> position_;  // scratch: column -> position in the current row
  std::vector<double> inverse_diagonal_;
  std::size_t bandwidth_ = 1;  // largest column - row + 1
  std::vector<double> spill_;  // per thread: scatter past its block of rows
  std::vector<double> r_, z_, p_, q_;
  std::unique_ptr<Amg> amg_;
};

}  // namespace mpsfem::mps
