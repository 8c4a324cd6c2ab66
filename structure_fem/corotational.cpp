#include "structure_fem/corotational.hpp"

#include <cmath>
#include <vector>

namespace mpsfem::fem {

void corotational_frames(const Mesh& mesh, const FrameSection& section, const Eigen::VectorXd& y,
                         Eigen::VectorXd& force, Eigen::SparseMatrix<double>* tangent) {
  force = Eigen::VectorXd::Zero(mesh.dofs());
  std::vector<Eigen::Triplet<double>> t;
  for (const auto& e : mesh.frames) {
    const int a = e[0], b = e[1];
    const double X = mesh.x[b] - mesh.x[a], Y = mesh.y[b] - mesh.y[a];
    const double L0 = std::hypot(X, Y), beta0 = std::atan2(Y, X);
    const double x = X + y[3 * b] - y[3 * a], yy = Y + y[3 * b + 1] - y[3 * a + 1];
    const double L = std::hypot(x, yy), beta = std::atan2(yy, x);
    const double c = x / L, s = yy / L;
    // Element rotation relative to the chord, wrapped to (-pi, pi].
    auto relative = [&](double theta) {
      const double r = theta + beta0 - beta;
      return std::atan2(std::sin(r), std::cos(r));
    };
    const double u = L - L0, t1 = relative(y[3 * a + 2]), t2 = relative(y[3 * b + 2]);
    const double N = section.EA / L0 * u;
    const double M1 = section.EI / L0 * (4 * t1 + 2 * t2), M2 = section.EI / L0 * (2 * t1 + 4 * t2);
    Eigen::Matrix<double, 3, 6> B;
    B << -c, -s, 0, c, s, 0,                 //
        -s / L, c / L, 1, s / L, -c / L, 0,  //
        -s / L, c / L, 0, s / L, -c / L, 1;
    const Eigen::Vector3d fl(N, M1, M2);
    const Eigen::Matrix<double, 6, 1> fe = B.transpose() * fl;
    const int dofs[6] = {3 * a, 3 * a + 1, 3 * a + 2, 3 * b, 3 * b + 1, 3 * b + 2};
    for (int i = 0; i < 6; ++i) force[dofs[i]] += fe[i];
    if (!tangent) continue;
    Eigen::Matrix3d kl;
    kl << section.EA / L0, 0, 0, 0, 4 * section.EI / L0, 2 * section.EI / L0, 0,
        2 * section.EI / L0, 4 * section.EI / L0;
    Eigen::Matrix<double, 6, 1> r, z;
    r << -c, -s, 0, c, s, 0;
    z << s, -c, 0, -s, c, 0;
    const Eigen::Matrix<double, 6, 6> ke =
        B.transpose() * kl * B + z * z.transpose() * (N / L) +
        (r * z.transpose() + z * r.transpose()) * ((M1 + M2) / (L * L));
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) t.emplace_back(dofs[i], dofs[j], ke(i, j));
  }
  if (tangent) {
    tangent->resize(mesh.dofs(), mesh.dofs());
    tangent->setFromTriplets(t.begin(), t.end());
  }
}

}  // namespace mpsfem::fem
