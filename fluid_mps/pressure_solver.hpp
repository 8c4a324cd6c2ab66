#pragma once
// The pressure Poisson equation's linear solve: a symmetric positive definite matrix in
// compressed rows (column indices sorted in each row), preconditioned conjugate gradients with
// incomplete Cholesky IC(0) or Jacobi, warm-started from the previous pressure.
#include <cstdint>
#include <memory>
#include <vector>

#include "case.pb.h"

namespace mpsfem::mps {
class Amg;
}

namespace mpsfem::mps {

struct CsrMatrix {
  std::vector<std::int64_t> row{0};
  std::vector<std::int32_t> col;
  std::vector<double> val;
  std::size_t rows() const { return row.size() - 1; }
  void clear() {
    row.assign(1, 0);
    col.clear();
    val.clear();
  }
};

struct SolveStats {
  int iterations = 0;
  double residual = 0.0;  // ||b - A x|| / ||b||
  bool converged = false;
};

class PressureSolver {
 public:
  explicit PressureSolver(config::Fluid::Preconditioner kind);
  ~PressureSolver();
  // Solves A x = b from the initial guess in x.
  SolveStats solve(const CsrMatrix& a, const std::vector<double>& b, std::vector<double>& x,
                   double tolerance, int max_iterations);

 private:
  void factorize(const CsrMatrix& a);
  void precondition(const std::vector<double>& r, std::vector<double>& z);

  config::Fluid::Preconditioner kind_;
  // IC(0) in its ILU(0) form: unit lower L and upper U = D L^T on A's pattern.
  CsrMatrix lu_;
  std::vector<std::int64_t> diagonal_;  // position of each row's diagonal in lu_
  std::vector<std::int32_t> position_;  // scratch: column -> position in the current row
  std::vector<double> inverse_diagonal_;
  std::vector<double> r_, z_, p_, q_;
  std::unique_ptr<Amg> amg_;
};

}  // namespace mpsfem::mps
