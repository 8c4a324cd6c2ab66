#pragma once
// The constants of the particle interaction models, computed once on the initial lattice.
#include "case.pb.h"

namespace mpsfem::mps {

struct Model {
  double l0, re_small, re_lap;  // radii of Table 1
  double n0_small;              // Eq. 9 on the full lattice, radius re_small
  double n0_lap;                // the same with the Laplacian's radius
  double lambda;                // Eq. 7
  double rate_norm;             // sum of -W'(r) r on the lattice (radius re_small)
  double f0;                    // |F| of Eq. 11 for a particle on a flat free surface
};

Model lattice_model(const config::Fluid& fluid);

}  // namespace mpsfem::mps
