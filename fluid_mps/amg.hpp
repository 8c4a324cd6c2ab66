#pragma once
// Algebraic multigrid preconditioner for the PPE, built on the matrix's nearest ring (the rest
// lumped onto the diagonal): plain aggregation of strongly connected particles, Galerkin coarse
// matrices, damped Jacobi smoothing (parallel), and a dense Cholesky solve on the coarsest
// level. One symmetric W-cycle (each coarse level visited twice per visit of the level above)
// is applied per conjugate-gradient iteration, so the iteration count stays flat as the
// resolution, and with it the number of levels, grows.
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "fluid_mps/pressure_solver.hpp"

namespace mpsfem::mps {

class Amg {
 public:
  // From the PPE's upper triangle (each row's diagonal first) and its bandwidth (the largest
  // column - row + 1).
  void setup(const CsrMatrix& upper, std::size_t bandwidth);
  // z = (W-cycle) r, from a zero initial guess. r and z are swapped in as the finest level's
  // right-hand side and solution (no copies); r is handed back as it came.
  void apply(std::vector<double>& r, std::vector<double>& z);

 private:
  struct Level {
    CsrMatrix a;  // this level's matrix, whole rows (level 0: the PPE's nearest ring)
    std::vector<double> inverse_diagonal;
    std::vector<std::int32_t> aggregate;  // fine row -> coarse row
    // Fine rows by aggregate (ascending): restriction gathers, in the order a scatter adds.
    std::vector<std::int32_t> members, member_start;
    // Solution, right-hand side, a Jacobi sweep's target, the first of two visits' solution.
    std::vector<double> x, b, r, y;
  };
  void sparsify(const CsrMatrix& upper, std::size_t bandwidth, CsrMatrix& kept);
  void build_coarse(Level& fine, Level& coarse);
  void cycle(std::size_t level);

  std::vector<Level> levels_;  // grown once, reused by every setup
  std::size_t used_ = 0;       // levels of the current hierarchy
  Eigen::MatrixXd dense_;      // the coarsest matrix
  Eigen::LLT<Eigen::MatrixXd> coarsest_;
  std::vector<std::int32_t> cursor_;
  std::vector<float> row_max_;  // per row: its largest off-diagonal magnitude
  // One thread's block of a Galerkin product's rows, before they are copied into place, and
  // where each coarse column of the row being summed sits in them.
  struct Rows {
    std::vector<std::int32_t> marker, col;
    std::vector<float> val;
    std::vector<std::int64_t> length;  // entries of each row of the block
  };
  std::vector<Rows> thread_rows_;
  std::vector<double> scale_;       // 1 / sqrt(a_ii) of the PPE
  std::vector<double> lumped_;      // per row: the dropped entries' sum
  std::vector<std::int64_t> next_;  // per row: where its next kept entry goes
};

}  // namespace mpsfem::mps
