#include "structure_fem/modal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace mpsfem::fem {

Modes natural_modes(const Model& model, int count) {
  const std::vector<int>& free = model.free_dofs();
  const int n = static_cast<int>(free.size());
  if (n > 6000)
    throw UserError("modal analysis is dense: " + std::to_string(n) +
                    " degrees of freedom are too many (at most 6000)");
  const Eigen::MatrixXd k_full(model.stiffness()), m_full(model.mass());
  Eigen::MatrixXd k(n, n), m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      k(i, j) = k_full(free[i], free[j]);
      m(i, j) = m_full(free[i], free[j]);
    }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m);
  if (solver.info() != Eigen::Success)
    throw UserError("modal analysis: the eigensolver did not converge");
  const Eigen::VectorXd& w2 = solver.eigenvalues();
  const double zero = 1e-10 * w2.maxCoeff();
  Modes modes;
  count = std::min(count, n);
  modes.shapes = Eigen::MatrixXd::Zero(model.mesh().dofs(), count);
  for (int q = 0; q < count; ++q) {
    const bool rigid = w2[q] < zero;
    modes.rigid_body_modes += rigid;
    modes.frequencies.push_back(rigid ? 0.0 : std::sqrt(w2[q]) / (2.0 * std::numbers::pi));
    for (int i = 0; i < n; ++i) modes.shapes(free[i], q) = solver.eigenvectors()(i, q);
  }
  return modes;
}

}  // namespace mpsfem::fem
