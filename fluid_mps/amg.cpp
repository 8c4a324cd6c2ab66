#include "fluid_mps/amg.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace mpsfem::mps {

namespace {

constexpr std::size_t kCoarsest = 100;  // rows solved directly
constexpr double kStrength = 0.5;       // strong: |a_ij| >= kStrength max_k |a_ik|
// Jacobi damping. Every level is weakly diagonally dominant, so lambda_max(D^-1 A) <= 2
// (Gershgorin) and a sweep contracts for any omega < 1. The higher-order Laplacian's PPE has
// lambda_max(D^-1 A) of about 1.44, where 0.9 damps its upper modes faster than 0.6 did
// (docs/performance.md, "The smoother's damping").
constexpr double kOmega = 0.9;
constexpr int kSweeps = 2;  // pre- and post-smoothing sweeps
// Plain aggregation's piecewise-constant prolongation under-corrects smooth errors: the coarse
// correction is scaled up (the cycle stays symmetric, so conjugate gradients still apply).
constexpr double kOverCorrection = 2.0;
// The cycle runs on the PPE's nearest ring only: entries with |a_ij| >= kDrop sqrt(a_ii a_jj)
// (on the lattice the 8 nearest of the Laplacian's 12 neighbours at 2.1 l0, or of its 48 at
// 4.01 l0), the rest lumped onto the diagonal so that row sums, and with them the smooth modes'
// null space, are kept.
constexpr double kDrop = 0.04;
// Levels this small run on one thread: their loops cost less than starting the team.
constexpr std::size_t kParallelRows = 2000;

// For each row i of slice s: done(i, b_i - (A x)_i), the slice's rows summed side by side.
template <class Done>
inline void slice_residual(const SlicedMatrix& a, const std::vector<double>& x,
                           const std::vector<double>& b, std::size_t s, Done&& done) {
  constexpr std::size_t S = SlicedMatrix::kSlice;
  const std::size_t i0 = s * S, lanes = std::min(S, a.rows() - i0);
  double sum[S];
  for (std::size_t l = 0; l < S; ++l) sum[l] = l < lanes ? b[i0 + l] : 0.0;
  for (std::int64_t p = a.start[s]; p < a.start[s + 1]; p += S)
    for (std::size_t l = 0; l < S; ++l) sum[l] -= a.val[p + l] * x[a.col[p + l]];
  for (std::size_t l = 0; l < lanes; ++l) done(i0 + l, sum[l]);
}

// done(i, b_i - (A x)_i) for every row, slices in parallel.
template <class Done>
inline void for_each_residual(const SlicedMatrix& a, const std::vector<double>& x,
                              const std::vector<double>& b, Done&& done) {
#pragma omp parallel for schedule(static) if (a.rows() > kParallelRows)
  for (std::size_t s = 0; s < a.slices(); ++s) slice_residual(a, x, b, s, done);
}

// r = b - A x.
inline void residual(const SlicedMatrix& a, const std::vector<double>& x,
                     const std::vector<double>& b, std::vector<double>& r) {
  for_each_residual(a, x, b, [&](std::size_t i, double v) { r[i] = v; });
}

}  // namespace

template <class Length>
void SlicedMatrix::shape(std::size_t rows, Length&& length) {
  row_count = rows;
  const std::size_t count = (rows + kSlice - 1) / kSlice;
  start.resize(count + 1);
  start[0] = 0;
  for (std::size_t s = 0; s < count; ++s) {
    std::int64_t width = 0;
    for (std::size_t i = s * kSlice; i < std::min(rows, (s + 1) * kSlice); ++i)
      width = std::max<std::int64_t>(width, length(i));
    start[s + 1] = start[s] + width * static_cast<std::int64_t>(kSlice);
  }
  col.resize(start[count]);
  val.resize(start[count]);
  // Padding past each row's length: the row's own column (past the last row, the slice's first
  // row's), and 0.
#pragma omp parallel for schedule(static) if (rows > kParallelRows)
  for (std::size_t s = 0; s < count; ++s)
    for (std::size_t l = 0; l < kSlice; ++l) {
      const std::size_t i = s * kSlice + l;
      const std::int64_t from = i < rows ? length(i) : 0;
      for (std::int64_t p = start[s] + from * kSlice + l; p < start[s + 1]; p += kSlice) {
        col[p] = static_cast<std::int32_t>(i < rows ? i : s * kSlice);
        val[p] = 0.0f;
      }
    }
}

// A graph Laplacian of the kept pairs plus the same Dirichlet part as A: symmetric positive
// definite, and spectrally equivalent to A, so it preconditions A's conjugate gradients at a
// fifth of the memory traffic per sweep. A row that would keep no diagonal keeps A's. The test
// |a_ij| < kDrop sqrt(a_ii a_jj) reads |a_ij| s_i s_j < kDrop with s = 1 / sqrt(a_ii), one
// multiplication per entry. Whole rows come from the upper triangle: row i's part below the
// diagonal is column i above it, in rows i - bandwidth < j < i, so each thread walks the rows of
// its block and the bandwidth before it in order; each row then meets its entries in ascending
// column order, as it would in a whole row. Two passes (count, then fill), rows in parallel.
void Amg::sparsify(const CsrMatrix& u, std::size_t bandwidth, SlicedMatrix& kept) {
  const auto n = static_cast<std::int64_t>(u.rows());
  scale_.resize(n);
  lumped_.resize(n);
  next_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    scale_[i] = 1.0 / std::sqrt(static_cast<double>(u.val[u.row[i]]));
  auto dropped = [&](std::int64_t row, std::int64_t col, float v) {
    return std::fabs(v) * scale_[row] * scale_[col] < kDrop;
  };
  // visit(row, column, value) for each entry of rows [lo, hi) below the diagonal, in ascending
  // column order for each row; then for each above it.
  auto below = [&](std::int64_t lo, std::int64_t hi, auto&& visit) {
    for (std::int64_t j = std::max<std::int64_t>(0, lo - static_cast<std::int64_t>(bandwidth));
         j < hi; ++j)
      for (std::int64_t k = u.row[j] + 1; k < u.row[j + 1]; ++k) {
        const std::int32_t i = u.col[k];
        if (i >= hi) break;
        if (i >= lo) visit(i, j, u.val[k]);
      }
  };
  auto above = [&](std::int64_t lo, std::int64_t hi, auto&& visit) {
    for (std::int64_t i = lo; i < hi; ++i)
      for (std::int64_t k = u.row[i] + 1; k < u.row[i + 1]; ++k) visit(i, u.col[k], u.val[k]);
  };
#pragma omp parallel
  {
    const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::int64_t lo = n * t / nt, hi = n * (t + 1) / nt;
    for (std::int64_t i = lo; i < hi; ++i) {
      lumped_[i] = 0.0;
      next_[i] = 1;  // the diagonal
    }
    auto count = [&](std::int64_t i, std::int64_t j, float v) {
      if (dropped(i, j, v))
        lumped_[i] += v;
      else
        ++next_[i];
    };
    below(lo, hi, count);
    above(lo, hi, count);
  }
  kept.shape(n, [&](std::size_t i) { return next_[i]; });
#pragma omp parallel
  {
    const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::int64_t lo = n * t / nt, hi = n * (t + 1) / nt;
    auto put = [&](std::int64_t i, std::int64_t j, float v) {
      const std::int64_t p =
          kept.first(i) + next_[i]++ * static_cast<std::int64_t>(SlicedMatrix::kSlice);
      kept.col[p] = static_cast<std::int32_t>(j);
      kept.val[p] = v;
    };
    auto fill = [&](std::int64_t i, std::int64_t j, float v) {
      if (!dropped(i, j, v)) put(i, j, v);
    };
    for (std::int64_t i = lo; i < hi; ++i) next_[i] = 0;
    below(lo, hi, fill);
    for (std::int64_t i = lo; i < hi; ++i) {
      const double a_ii = u.val[u.row[i]], d = a_ii + lumped_[i];
      put(i, i, dominant_diagonal(d > 1e-12 * a_ii ? d : a_ii));
    }
    above(lo, hi, fill);
  }
}

void Amg::setup(const CsrMatrix& upper, std::size_t bandwidth) {
  // The hierarchy is rebuilt every step (the particles move) into the same Level objects, so
  // that after the first steps no level allocates.
  if (levels_.empty()) levels_.emplace_back();
  sparsify(upper, bandwidth, levels_[0].a);
  used_ = 1;
  while (true) {
    Level& fine = levels_[used_ - 1];
    const std::size_t n = fine.a.rows();
    fine.inverse_diagonal.resize(n);
#pragma omp parallel for schedule(static) if (n > kParallelRows)
    for (std::size_t i = 0; i < n; ++i)
      for (std::int64_t p = fine.a.first(i); p < fine.a.end(i); p += SlicedMatrix::kSlice)
        if (fine.a.col[p] == static_cast<std::int32_t>(i)) {  // the padding comes after it
          fine.inverse_diagonal[i] = 1.0 / fine.a.val[p];
          break;
        }
    if (used_ > 1) {  // the finest level's solution and right-hand side are apply's vectors
      fine.x.resize(n);
      fine.b.resize(n);
      fine.y.resize(n);
    }
    fine.r.resize(n);
    if (n <= kCoarsest) break;
    if (levels_.size() == used_) levels_.emplace_back();
    build_coarse(levels_[used_ - 1], levels_[used_]);
    if (levels_[used_].a.rows() * 10 > n * 9) break;  // aggregation stalled
    ++used_;
  }
  const Level& last = levels_[used_ - 1];
  const std::size_t n = last.a.rows();
  dense_.setZero(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t p = last.a.first(i); p < last.a.end(i); p += SlicedMatrix::kSlice)
      dense_(i, last.a.col[p]) += last.a.val[p];  // padding adds 0 to the diagonal
  coarsest_.compute(dense_);
}

void Amg::build_coarse(Level& fine, Level& coarse) {
  const SlicedMatrix& a = fine.a;
  constexpr auto S = static_cast<std::int64_t>(SlicedMatrix::kSlice);
  const std::size_t n = a.rows();
  auto strong = [&](std::size_t i, std::int64_t k, double row_max) {
    return a.col[k] != static_cast<std::int32_t>(i) && -a.val[k] >= kStrength * row_max;
  };
  row_max_.assign(n, 0.0f);
  std::vector<float>& row_max = row_max_;
#pragma omp parallel for schedule(static) if (n > kParallelRows)
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t k = a.first(i); k < a.end(i); k += S)
      if (a.col[k] != static_cast<std::int32_t>(i)) row_max[i] = std::max(row_max[i], -a.val[k]);
  // Pass 1: a free row whose strong neighbours are all free seeds an aggregate with them.
  fine.aggregate.assign(n, -1);
  std::int32_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (fine.aggregate[i] >= 0) continue;
    bool free = true;
    for (std::int64_t k = a.first(i); k < a.end(i) && free; k += S)
      if (strong(i, k, row_max[i]) && fine.aggregate[a.col[k]] >= 0) free = false;
    if (!free) continue;
    fine.aggregate[i] = count;
    for (std::int64_t k = a.first(i); k < a.end(i); k += S)
      if (strong(i, k, row_max[i])) fine.aggregate[a.col[k]] = count;
    ++count;
  }
  // Pass 2: the rest joins a strongly connected aggregate, or forms its own.
  for (std::size_t i = 0; i < n; ++i) {
    if (fine.aggregate[i] >= 0) continue;
    for (std::int64_t k = a.first(i); k < a.end(i); k += S)
      if (strong(i, k, row_max[i]) && fine.aggregate[a.col[k]] >= 0) {
        fine.aggregate[i] = fine.aggregate[a.col[k]];
        break;
      }
    if (fine.aggregate[i] < 0) fine.aggregate[i] = count++;
  }
  // Galerkin product with the piecewise-constant prolongation: sum the entries by aggregate.
  // Members of each aggregate, by counting sort.
  std::vector<std::int32_t>& start = fine.member_start;
  start.assign(count + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[fine.aggregate[i] + 1];
  for (std::int32_t I = 0; I < count; ++I) start[I + 1] += start[I];
  fine.members.resize(n);
  cursor_.assign(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    fine.members[cursor_[fine.aggregate[i]]++] = static_cast<std::int32_t>(i);
  // Coarse rows in parallel: each thread sums its block of aggregates into its own rows, which
  // are then copied into place (the same entries in the same order as one thread's).
  thread_rows_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  SlicedMatrix& c = coarse.a;
  length_.resize(count);
#pragma omp parallel if (n > kParallelRows)
  {
    const std::size_t t = omp_get_thread_num(), nt = omp_get_num_threads();
    const auto lo = static_cast<std::int32_t>(count * t / nt),
               hi = static_cast<std::int32_t>(count * (t + 1) / nt);
    Rows& mine = thread_rows_[t];
    mine.marker.assign(count, -1);
    mine.col.clear();
    mine.val.clear();
    for (std::int32_t I = lo; I < hi; ++I) {
      const auto first = static_cast<std::int32_t>(mine.col.size());
      for (std::int32_t m = start[I]; m < start[I + 1]; ++m) {
        const std::int32_t i = fine.members[m];
        for (std::int64_t k = a.first(i); k < a.end(i); k += S) {
          const std::int32_t J = fine.aggregate[a.col[k]];
          if (mine.marker[J] < first) {
            mine.marker[J] = static_cast<std::int32_t>(mine.col.size());
            mine.col.push_back(J);
            mine.val.push_back(a.val[k]);
          } else {
            mine.val[mine.marker[J]] += a.val[k];
          }
        }
      }
      length_[I] = static_cast<std::int32_t>(mine.col.size()) - first;
    }
#pragma omp barrier
#pragma omp single
    c.shape(count, [&](std::size_t I) { return length_[I]; });
    // its implicit barrier: the layout is known
    std::size_t from = 0;  // row I's first entry in mine
    for (std::int32_t I = lo; I < hi; ++I)
      for (std::int64_t k = c.first(I), e = 0; e < length_[I]; k += S, ++e, ++from) {
        c.col[k] = mine.col[from];
        c.val[k] = mine.val[from];
      }
  }
}

void Amg::cycle(std::size_t l) {
  Level& L = levels_[l];
  const std::size_t n = L.a.rows();
  if (l + 1 == used_) {
    Eigen::Map<const Eigen::VectorXd> b(L.b.data(), n);
    Eigen::Map<Eigen::VectorXd>(L.x.data(), n) = coarsest_.solve(b);
    return;
  }
  // Damped Jacobi, x + omega D^-1 (b - A x), into r, which then becomes x. From the zero initial
  // guess the first sweep's residual is b itself: one product saved.
  auto smooth = [&](bool from_zero) {
    for (int s = 0; s < kSweeps; ++s) {
      if (from_zero && s == 0) {
#pragma omp parallel for schedule(static) if (n > kParallelRows)
        for (std::size_t i = 0; i < n; ++i) L.x[i] = kOmega * L.inverse_diagonal[i] * L.b[i];
        continue;
      }
      for_each_residual(L.a, L.x, L.b, [&](std::size_t i, double v) {
        L.r[i] = L.x[i] + kOmega * L.inverse_diagonal[i] * v;
      });
      L.x.swap(L.r);
    }
  };
  smooth(true);
  Level& C = levels_[l + 1];
  const std::size_t coarse_rows = C.a.rows();
  residual(L.a, L.x, L.b, L.r);  // restriction P^T (b - A x)
#pragma omp parallel for schedule(static) if (n > kParallelRows)
  for (std::size_t I = 0; I < coarse_rows; ++I) {
    double s = 0.0;
    for (std::int32_t m = L.member_start[I]; m < L.member_start[I + 1]; ++m) s += L.r[L.members[m]];
    C.b[I] = s;
  }
  cycle(l + 1);
  if (l + 2 < used_) {
    // The W-cycle's second visit, on what the first left of the coarse residual (a direct
    // solve leaves none): the correction then no longer degrades with the number of levels.
    C.y.swap(C.x);
    residual(C.a, C.y, C.b, C.r);
    C.b.swap(C.r);
    cycle(l + 1);
#pragma omp parallel for schedule(static) if (coarse_rows > kParallelRows)
    for (std::size_t I = 0; I < coarse_rows; ++I) C.x[I] += C.y[I];
  }
#pragma omp parallel for schedule(static) if (n > kParallelRows)
  for (std::size_t i = 0; i < n; ++i)
    L.x[i] += kOverCorrection * C.x[L.aggregate[i]];  // prolongation
  smooth(false);
}

void Amg::apply(std::vector<double>& r, std::vector<double>& z) {
  Level& top = levels_[0];
  z.resize(top.a.rows());
  top.b.swap(r);
  top.x.swap(z);  // the cycle writes every entry of x before it reads one
  cycle(0);
  top.x.swap(z);
  top.b.swap(r);
}

}  // namespace mpsfem::mps
