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
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    cell_particles_[cursor_[particle_cell_[i]]++] = static_cast<std::int32_t>(i);

  // One pass over the 3x3 cell blocks, each thread into its region. The three cells of a block's
  // row are one range of cell_particles_. Every candidate is written and the count moves on only
  // for a neighbour: no branch on the distance, whose outcome is random once the flow has lost
  // the lattice (a mispredicted branch a candidate doubled the search's cost over a violent
  // run). A block that outgrows its region is counted to the end (its candidates written to a
  // spare buffer) and the pass repeated with regions a ninth larger than what each block needed.
  start_.resize(n);
  length_.resize(n);
  const int nt = omp_get_max_threads();
  needed_.resize(nt);
  spare_.resize(nt);
  if (region_.size() != static_cast<std::size_t>(nt) + 1) region_.assign(nt + 1, 0);
  while (true) {
    bool overflow = false;
#pragma omp parallel num_threads(nt) reduction(|| : overflow)
    {
      const std::size_t t = omp_get_thread_num();
      const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
      const std::int64_t base = region_[t], capacity = region_[t + 1] - base;
      std::int64_t used = 0;
      for (std::size_t i = lo; i < hi; ++i) {
        const int c = particle_cell_[i], cx = c % nx_, cy = c / nx_;
        const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, nx_ - 1);
        const int y0 = std::max(cy - 1, 0), y1 = std::min(cy + 1, ny_ - 1);
        std::int64_t candidates = 0;
        for (int jy = y0; jy <= y1; ++jy)
          candidates += cell_start_[jy * nx_ + x1 + 1] - cell_start_[jy * nx_ + x0];
        std::int32_t* out;
        if (used + candidates <= capacity) {
          out = index_.data() + base + used;
        } else {
          overflow = true;
          if (spare_[t].size() < static_cast<std::size_t>(candidates)) spare_[t].resize(candidates);
          out = spare_[t].data();
        }
        std::int32_t found = 0;
        const auto self = static_cast<std::int32_t>(i);
        for (int jy = y0; jy <= y1; ++jy)
          for (int k = cell_start_[jy * nx_ + x0]; k < cell_start_[jy * nx_ + x1 + 1]; ++k) {
            const std::int32_t j = cell_particles_[k];
            const double dx = x[j] - x[i], dy = y[j] - y[i];
            out[found] = j;
            found += static_cast<std::int32_t>((dx * dx + dy * dy < radius2_) & (j != self));
          }
        start_[i] = base + used;
        length_[i] = found;
        used += found;
      }
      needed_[t] = used;
    }
    if (!overflow) return;
    for (int t = 0; t < nt; ++t) region_[t + 1] = region_[t] + needed_[t] + needed_[t] / 8 + 64;
    if (index_.size() < static_cast<std::size_t>(region_[nt])) {
      // The repeated pass rewrites every list: free the old array before the larger one is
      // made, rather than copy it and hold both at once.
      std::vector<std::int32_t>().swap(index_);
      index_.resize(region_[nt]);
    }
  }
}

std::size_t NeighborList::total() const {
  std::size_t sum = 0;
  for (std::int32_t l : length_) sum += l;
  return sum;
}

void NeighborList::compact(std::vector<std::int64_t>& offsets,
                           std::vector<std::int32_t>& indices) const {
  const std::size_t n = length_.size();
  offsets.assign(n > 0 ? n + 1 : 0, 0);
  for (std::size_t i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + length_[i];
  indices.resize(n > 0 ? offsets[n] : 0);
  for (std::size_t i = 0; i < n; ++i) std::copy(begin(i), end(i), indices.begin() + offsets[i]);
}

void NeighborList::restore(const std::vector<std::int64_t>& offsets,
                           std::vector<std::int32_t> indices) {
  const std::size_t n = offsets.empty() ? 0 : offsets.size() - 1;
  start_.assign(offsets.begin(), offsets.begin() + static_cast<std::ptrdiff_t>(n));
  length_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    length_[i] = static_cast<std::int32_t>(offsets[i + 1] - offsets[i]);
  index_ = std::move(indices);
  region_.clear();  // the next build lays its regions out afresh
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
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  order.resize(last - first);
  for (std::size_t i = first; i < last; ++i)
    order[cursor_[particle_cell_[i]]++] = static_cast<std::int32_t>(i);
}

}  // namespace mpsfem::mps
