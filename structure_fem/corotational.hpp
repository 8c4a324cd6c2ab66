#pragma once
// Co-rotational frames (Crisfield): each element's rigid rotation is taken out exactly and the
// remaining small deformation (stretch, two end rotations) is elastic, so that large
// displacements and rotations cost no spurious strain.
#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "structure_fem/mesh.hpp"

namespace mpsfem::fem {

struct FrameSection {
  double EA, EI;
};

// Internal nodal forces f(y) and, when tangent is not null, the tangent stiffness dF/dy.
void corotational_frames(const Mesh& mesh, const FrameSection& section, const Eigen::VectorXd& y,
                         Eigen::VectorXd& force, Eigen::SparseMatrix<double>* tangent);

}  // namespace mpsfem::fem
