#pragma once
// Cell list and contiguous neighbour lists, rebuilt every step and shared by every operator of
// that step. Neighbours are stored within the largest radius (the Laplacian's); operators with a
// smaller radius filter on distance. Each thread writes the lists of its block of particles in
// place, into its own region of one array (regions are sized from the last build, with a
// margin), so a particle's list is contiguous and the blocks need no copying; between regions
// there is slack. No allocation once the arrays have grown.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "fluid_mps/particles.hpp"

namespace mpsfem::mps {

class NeighborList {
 public:
  // Cells of size `radius` covering [lower, upper] with a margin; particles outside are clamped
  // into the border cells (they are caught by the solver's tank check).
  void configure(double radius, const std::array<double, kDim>& lower,
                 const std::array<double, kDim>& upper);
  void build(const Particles& ps);

  const std::int32_t* begin(std::size_t i) const { return index_.data() + start_[i]; }
  const std::int32_t* end(std::size_t i) const { return begin(i) + length_[i]; }
  std::size_t total() const;  // neighbours listed, over all particles

  // The lists in compressed rows (offsets from 0, then the indices), for restart files (the
  // viscous term of the next step reads them), and back.
  void compact(std::vector<std::int64_t>& offsets, std::vector<std::int32_t>& indices) const;
  void restore(const std::vector<std::int64_t>& offsets, std::vector<std::int32_t> indices);

  // Calls visit(j) for every particle in the cells around (x, y), as of the last build.
  template <class Visit>
  void near(double x, double y, Visit&& visit) const {
    const int c = cell_of(x, y), cx = c % nx_, cy = c / nx_;
    for (int jy = std::max(cy - 1, 0); jy <= std::min(cy + 1, ny_ - 1); ++jy)
      for (int jx = std::max(cx - 1, 0); jx <= std::min(cx + 1, nx_ - 1); ++jx)
        for (int k = cell_start_[jy * nx_ + jx]; k < cell_start_[jy * nx_ + jx + 1]; ++k)
          visit(cell_particles_[k]);
  }

  // Every particle, sorted by cell (stable), as of the last build.
  const std::vector<std::int32_t>& by_cell() const { return cell_particles_; }

  // Fluid particles [first, last) sorted by cell: the permutation new -> old.
  void cell_order(const Particles& ps, std::size_t first, std::size_t last,
                  std::vector<std::int32_t>& order);

 private:
  int cell_of(double x, double y) const;

  double radius_ = 0.0, radius2_ = 0.0;
  std::array<double, kDim> origin_{};
  int nx_ = 0, ny_ = 0;
  std::vector<std::int32_t> cell_start_, cell_particles_, particle_cell_;
  std::vector<std::int32_t> cursor_;  // counting sort's next slot per cell
  std::vector<std::int64_t> start_;   // where each particle's list begins in index_
  std::vector<std::int32_t> length_;  // and its length
  std::vector<std::int32_t> index_;
  std::vector<std::int64_t> region_;  // thread t writes index_[region_[t], region_[t + 1])
  std::vector<std::int64_t> needed_;  // per thread: entries its block listed in the last pass
  std::vector<std::vector<std::int32_t>> spare_;  // per thread: candidates past a full region
};

}  // namespace mpsfem::mps
