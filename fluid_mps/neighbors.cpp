#include "fluid_mps/neighbors.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace mpsfem::mps {

void NeighborList::configure(double radius, const std::array<double, kDim>& lower,
                             const std::array<double, kDim>& upper) {
  radius_ = radius;
  radius2_ = radius * radius;
  origin_ = {lower[0] - radius, lower[1] - radius};
  nx_ = static_cast<int>(std::ceil((upper[0] - lower[0]) / radius)) + 3;
  ny_ = static_cast<int>(std::ceil((upper[1] - lower[1]) / radius)) + 3;
}

int NeighborList::cell_of(double x, double y) const {
  const int cx = std::clamp(static_cast<int>((x - origin_[0]) / radius_), 0, nx_ - 1);
  const int cy = std::clamp(static_cast<int>((y - origin_[1]) / radius_), 0, ny_ - 1);
  return cy * nx_ + cx;
}

void NeighborList::build(const Particles& ps) {
  const std::size_t n = ps.size();
  const double* x = ps.r[0].data();
  const double* y = ps.r[1].data();
  // Counting sort of particles into cells.
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  particle_cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    particle_cell_[i] = cell_of(x[i], y[i]);
    ++cell_start_[particle_cell_[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_particles_.resize(n);
  count_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    cell_particles_[count_[particle_cell_[i]]++] = static_cast<std::int32_t>(i);

  // One pass over the 3x3 cell blocks: each thread lists the neighbours of its block of
  // particles in its own buffer, which goes into the contiguous list once the offsets are known.
  // The three cells of a block's row are one range of cell_particles_. Every candidate is
  // written and the count moves on only for a neighbour: no branch on the distance, whose
  // outcome is random once the flow has lost the lattice (a mispredicted branch a candidate
  // doubled the search's cost over a violent run).
  offset_.resize(n + 1);
  count_.resize(n);
  thread_index_.resize(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  {
    const std::size_t t = omp_get_thread_num(), nt = omp_get_num_threads();
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
    std::vector<std::int32_t>& mine = thread_index_[t];
    std::size_t used = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      const int c = particle_cell_[i], cx = c % nx_, cy = c / nx_;
      const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, nx_ - 1);
      const int y0 = std::max(cy - 1, 0), y1 = std::min(cy + 1, ny_ - 1);
      std::size_t candidates = 0;
      for (int jy = y0; jy <= y1; ++jy)
        candidates += cell_start_[jy * nx_ + x1 + 1] - cell_start_[jy * nx_ + x0];
      if (mine.size() < used + candidates) mine.resize(2 * (used + candidates));
      std::int32_t* out = mine.data() + used;
      std::size_t found = 0;
      const auto self = static_cast<std::int32_t>(i);
      for (int jy = y0; jy <= y1; ++jy)
        for (int k = cell_start_[jy * nx_ + x0]; k < cell_start_[jy * nx_ + x1 + 1]; ++k) {
          const std::int32_t j = cell_particles_[k];
          const double dx = x[j] - x[i], dy = y[j] - y[i];
          out[found] = j;
          found += static_cast<std::size_t>((dx * dx + dy * dy < radius2_) & (j != self));
        }
      count_[i] = static_cast<std::int32_t>(found);
      used += found;
    }
#pragma omp barrier
#pragma omp single
    {
      offset_[0] = 0;
      for (std::size_t i = 0; i < n; ++i) offset_[i + 1] = offset_[i] + count_[i];
      if (index_.size() < static_cast<std::size_t>(offset_[n]))
        index_.resize(offset_[n] + offset_[n] / 8);
    }
    std::copy(mine.begin(), mine.begin() + static_cast<std::ptrdiff_t>(used),
              index_.begin() + offset_[lo]);
  }
}

void NeighborList::cell_order(const Particles& ps, std::size_t first, std::size_t last,
                              std::vector<std::int32_t>& order) {
  // Counting sort by cell (stable, like the build's): no allocation once the arrays have grown.
  particle_cell_.resize(ps.size());
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (std::size_t i = first; i < last; ++i) {
    particle_cell_[i] = cell_of(ps.r[0][i], ps.r[1][i]);
    ++cell_start_[particle_cell_[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  count_.assign(cell_start_.begin(), cell_start_.end() - 1);
  order.resize(last - first);
  for (std::size_t i = first; i < last; ++i)
    order[count_[particle_cell_[i]]++] = static_cast<std::int32_t>(i);
}

}  // namespace mpsfem::mps
