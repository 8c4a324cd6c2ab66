#pragma once
// Natural frequencies and mode shapes: the generalized eigenproblem K phi = w^2 M phi on the free
// degrees of freedom (dense; meshes up to a few thousand degrees of freedom).
#include <Eigen/Dense>
#include <vector>

#include "structure_fem/model.hpp"

namespace mpsfem::fem {

struct Modes {
  std::vector<double> frequencies;  // Hz, ascending, rigid-body modes included as 0
  Eigen::MatrixXd shapes;           // full-size, one column per mode, M-normalized
  int rigid_body_modes = 0;         // modes with w^2 below 1e-10 of the largest
};

Modes natural_modes(const Model& model, int count);

}  // namespace mpsfem::fem
