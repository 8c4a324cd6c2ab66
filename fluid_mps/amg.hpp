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

// A level's matrix in slices of kSlice consecutive rows, each slice padded to its longest row
// and stored entry by entry (the k-th entries of its rows side by side). A product then sums
// kSlice rows at once, so that their sums do not wait on each other, and the loop over the
// entries ends once a slice instead of once a row, whose length varies at random in a flow.
// Row i's entries lie at first(i), first(i) + kSlice, ... below end(i). A padding entry holds
// the row's own column and 0, which leaves every sum's bits as they are.
struct SlicedMatrix {
  static constexpr std::size_t kSlice = 4;
  std::size_t row_count = 0;
  std::vector<std::int64_t> start{0};  // per slice: its first entry
  std::vector<std::int32_t> col;
  std::vector<float> val;
  std::size_t rows() const { return row_count; }
  std::size_t slices() const { return start.size() - 1; }
  std::int64_t first(std::size_t i) const { return start[i / kSlice] + i % kSlice; }
  std::int64_t end(std::size_t i) const { return start[i / kSlice + 1]; }
  // The layout for rows of the given lengths (length(i) entries in row i), with the padding
  // past each row's length written; the rows' own entries are the caller's to write.
  template <class Length>
  void shape(std::size_t rows, Length&& length);
};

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
    SlicedMatrix a;  // this level's matrix, whole rows (level 0: the PPE's nearest ring)
    std::vector<double> inverse_diagonal;
    std::vector<std::int32_t> aggregate;  // fine row -> coarse row
    // Fine rows by aggregate (ascending): restriction gathers, in the order a scatter adds.
    std::vector<std::int32_t> members, member_start;
    // Solution, right-hand side, a Jacobi sweep's target, the first of two visits' solution.
    std::vector<double> x, b, r, y;
  };
  void sparsify(const CsrMatrix& upper, std::size_t bandwidth, SlicedMatrix& kept);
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
  };
  std::vector<Rows> thread_rows_;
  std::vector<double> scale_;         // 1 / sqrt(a_ii) of the PPE
  std::vector<double> lumped_;        // per row: the dropped entries' sum
  std::vector<std::int32_t> next_;    // per row: its kept entries, then the next one's index
  std::vector<std::int32_t> length_;  // per coarse row: its entries
};

}  // namespace mpsfem::mps
