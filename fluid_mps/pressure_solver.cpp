#include "fluid_mps/pressure_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "common/clock.hpp"
#include "fluid_mps/amg.hpp"

namespace mpsfem::mps {

namespace {

// Per-thread partial sums added in thread order: the same thread count gives the same bits.
class ThreadSums {
 public:
  void set(int t, double s) {
    if (t < kMaxThreads) partial_[t] = s;
  }
  double total() const {
    double s = 0.0;
    for (double v : partial_) s += v;
    return s;
  }

 private:
  static constexpr int kMaxThreads = 256;
  double partial_[kMaxThreads] = {};
};

// Sum of term(i) over i < n, each thread over its block of rows [n t / nt, n (t + 1) / nt).
// term may update the row it is called for (a vector update fused with its norm).
template <class Term>
double blocked_sum(std::size_t n, Term&& term) {
  ThreadSums sums;
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
    double s = 0.0;
    for (std::size_t i = lo; i < hi; ++i) s += term(i);
    sums.set(t, s);
  }
  return sums.total();
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return blocked_sum(a.size(), [&](std::size_t i) { return a[i] * b[i]; });
}

}  // namespace

// y = A x from the upper triangle: each stored a_ij (j > i) serves row i (gather) and row j
// (scatter), so the largest pass of an iteration reads half the matrix. Each thread owns a block
// of rows; what it scatters past its block goes to its spill buffer (columns lie within the
// bandwidth of the row), which the owners of those rows add after a barrier, in thread order;
// then each block is final, and the product returns x . y, summed as blocked_sum sums.
double PressureSolver::multiply(const std::vector<double>& x, std::vector<double>& y) {
  const CsrMatrix& a = *upper_;
  const std::size_t n = a.rows();
  ThreadSums sums;
#pragma omp parallel
  {
    const std::size_t t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
    double* spill = spill_.data() + t * bandwidth_;
    std::fill(spill, spill + bandwidth_, 0.0);
    std::fill(y.begin() + lo, y.begin() + hi, 0.0);
    for (std::size_t i = lo; i < hi; ++i) {
      const double xi = x[i];
      std::int64_t k = a.row[i];
      double s = a.val[k] * xi;  // the diagonal leads each row
      for (++k; k < a.row[i + 1]; ++k) {
        const std::size_t j = a.col[k];
        const double aij = a.val[k];
        s += aij * x[j];
        (j < hi ? y[j] : spill[j - hi]) += aij * xi;
      }
      y[i] += s;
    }
#pragma omp barrier
    for (std::size_t u = 0; u < t; ++u) {
      const std::size_t from = n * (u + 1) / nt;  // where thread u's spill starts
      for (std::size_t r = std::max(lo, from); r < std::min(hi, from + bandwidth_); ++r)
        y[r] += spill_[u * bandwidth_ + (r - from)];
    }
    double s = 0.0;
    for (std::size_t i = lo; i < hi; ++i) s += x[i] * y[i];
    sums.set(static_cast<int>(t), s);
  }
  return sums.total();
}

PressureSolver::PressureSolver(config::Fluid::Preconditioner kind)
    : kind_(kind),
      amg_(kind == config::Fluid::ALGEBRAIC_MULTIGRID ? std::make_unique<Amg>() : nullptr) {}

PressureSolver::~PressureSolver() = default;

void PressureSolver::factorize() {
  const CsrMatrix& a = *upper_;
  const std::size_t n = a.rows();
  std::size_t bandwidth = 1;
#pragma omp parallel for schedule(static) reduction(max : bandwidth)
  for (std::size_t i = 0; i < n; ++i)
    bandwidth = std::max<std::size_t>(bandwidth, a.col[a.row[i + 1] - 1] - i + 1);
  bandwidth_ = bandwidth;
  spill_.resize(static_cast<std::size_t>(omp_get_max_threads()) * bandwidth_);
  if (kind_ == config::Fluid::JACOBI) {
    inverse_diagonal_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) inverse_diagonal_[i] = 1.0 / a.val[a.row[i]];
    return;
  }
  if (amg_) {
    amg_->setup(a, bandwidth_);
    return;
  }
  // The whole matrix for IC(0), each row's columns ascending: a row's part below the diagonal
  // is the column above it, gathered while the rows are walked in order (diagonal_ is each
  // row's cursor until its own turn, and then stays on its diagonal).
  lu_.row.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    lu_.row[i + 1] += a.row[i + 1] - a.row[i];
    for (std::int64_t k = a.row[i] + 1; k < a.row[i + 1]; ++k) ++lu_.row[a.col[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) lu_.row[i + 1] += lu_.row[i];
  lu_.col.resize(lu_.row[n]);
  lu_.val.resize(lu_.row[n]);
  diagonal_.assign(lu_.row.begin(), lu_.row.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy(a.col.begin() + a.row[i], a.col.begin() + a.row[i + 1],
              lu_.col.begin() + diagonal_[i]);
    std::copy(a.val.begin() + a.row[i], a.val.begin() + a.row[i + 1],
              lu_.val.begin() + diagonal_[i]);
    for (std::int64_t k = a.row[i] + 1; k < a.row[i + 1]; ++k) {
      const std::int64_t m = diagonal_[a.col[k]]++;
      lu_.col[m] = static_cast<std::int32_t>(i);
      lu_.val[m] = a.val[k];
    }
  }
  position_.assign(n, -1);
  // ILU(0), IKJ order; for a symmetric matrix this is IC(0) with U = D L^T.
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t begin = lu_.row[i], end = lu_.row[i + 1];
    for (std::int64_t k = begin; k < end; ++k)
      position_[lu_.col[k]] = static_cast<std::int32_t>(k - begin);
    for (std::int64_t k = begin; k < diagonal_[i]; ++k) {
      const std::int32_t c = lu_.col[k];
      lu_.val[k] /= lu_.val[diagonal_[c]];
      for (std::int64_t m = diagonal_[c] + 1; m < lu_.row[c + 1]; ++m) {
        const std::int32_t pos = position_[lu_.col[m]];
        if (pos >= 0) lu_.val[begin + pos] -= lu_.val[k] * lu_.val[m];
      }
    }
    // A breakdown (non-positive pivot) falls back to the original diagonal for this row.
    if (!(lu_.val[diagonal_[i]] > 0.0)) lu_.val[diagonal_[i]] = a.val[a.row[i]];
    for (std::int64_t k = begin; k < end; ++k) position_[lu_.col[k]] = -1;
  }
}

void PressureSolver::precondition(std::vector<double>& r, std::vector<double>& z) {
  if (amg_) {
    amg_->apply(r, z);
    return;
  }
  const std::size_t n = r.size();
  if (kind_ == config::Fluid::JACOBI) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) z[i] = r[i] * inverse_diagonal_[i];
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {  // L y = r, unit diagonal
    double s = r[i];
    for (std::int64_t k = lu_.row[i]; k < diagonal_[i]; ++k) s -= lu_.val[k] * z[lu_.col[k]];
    z[i] = s;
  }
  for (std::size_t i = n; i-- > 0;) {  // U z = y
    double s = z[i];
    for (std::int64_t k = diagonal_[i] + 1; k < lu_.row[i + 1]; ++k)
      s -= lu_.val[k] * z[lu_.col[k]];
    z[i] = s / lu_.val[diagonal_[i]];
  }
}

SolveStats PressureSolver::solve(const CsrMatrix& upper, const std::vector<double>& b,
                                 std::vector<double>& x, double tolerance, int max_iterations) {
  const std::size_t n = upper.rows();
  upper_ = &upper;
  SolveStats stats;
  if (n == 0) {
    stats.converged = true;
    return stats;
  }
  const double start = wall_seconds();
  factorize();
  stats.setup_seconds = wall_seconds() - start;
  r_.resize(n);
  z_.resize(n);
  p_.resize(n);
  q_.resize(n);
  multiply(x, q_);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) r_[i] = b[i] - q_[i];
  const double b_norm = std::sqrt(dot(b, b));
  const double scale = b_norm > 0.0 ? b_norm : 1.0;
  stats.residual = std::sqrt(dot(r_, r_)) / scale;
  if (stats.residual <= tolerance) {
    stats.converged = true;
    return stats;
  }
  precondition(r_, z_);
  p_ = z_;
  double rz = dot(r_, z_);
  for (int it = 1; it <= max_iterations; ++it) {
    const double alpha = rz / multiply(p_, q_);
    const double rr = blocked_sum(n, [&](std::size_t i) {
      x[i] += alpha * p_[i];
      r_[i] -= alpha * q_[i];
      return r_[i] * r_[i];
    });
    stats.iterations = it;
    stats.residual = std::sqrt(rr) / scale;
    if (!std::isfinite(stats.residual)) break;
    if (stats.residual <= tolerance) {
      stats.converged = true;
      break;
    }
    precondition(r_, z_);
    const double rz_new = dot(r_, z_);
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p_[i] = z_[i] + beta * p_[i];
  }
  return stats;
}

}  // namespace mpsfem::mps
