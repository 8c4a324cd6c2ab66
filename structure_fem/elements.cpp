#include "structure_fem/elements.hpp"

#include <cmath>

namespace mpsfem::fem {

void frame_matrices(double x1, double y1, double x2, double y2, double t, const Material& mat,
                    bool lumped, Matrix6& k, Matrix6& m) {
  const double dx = x2 - x1, dy = y2 - y1, L = std::hypot(dx, dy);
  const double c = dx / L, s = dy / L;
  const double A = t, I = t * t * t / 12.0;
  const double ea = mat.E * A / L, ei = mat.E * I / (L * L * L);
  Matrix6 kl = Matrix6::Zero();
  kl(0, 0) = kl(3, 3) = ea;
  kl(0, 3) = kl(3, 0) = -ea;
  const double b[4][4] = {{12, 6 * L, -12, 6 * L},
                          {6 * L, 4 * L * L, -6 * L, 2 * L * L},
                          {-12, -6 * L, 12, -6 * L},
                          {6 * L, 2 * L * L, -6 * L, 4 * L * L}};
  const int bend[4] = {1, 2, 4, 5};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) kl(bend[i], bend[j]) = ei * b[i][j];
  Matrix6 ml = Matrix6::Zero();
  const double mass = mat.rho * A * L;
  if (lumped) {
    ml(0, 0) = ml(1, 1) = ml(3, 3) = ml(4, 4) = 0.5 * mass;
    ml(2, 2) = ml(5, 5) =
        mass * L * L / 78.0;  // keeps the rotational inertia of the consistent matrix
  } else {
    ml(0, 0) = ml(3, 3) = mass / 3.0;
    ml(0, 3) = ml(3, 0) = mass / 6.0;
    const double q[4][4] = {{156, 22 * L, 54, -13 * L},
                            {22 * L, 4 * L * L, 13 * L, -3 * L * L},
                            {54, 13 * L, 156, -22 * L},
                            {-13 * L, -3 * L * L, -22 * L, 4 * L * L}};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) ml(bend[i], bend[j]) = mass / 420.0 * q[i][j];
  }
  Matrix6 T = Matrix6::Zero();
  for (int n = 0; n < 2; ++n) {
    T(3 * n, 3 * n) = c;
    T(3 * n, 3 * n + 1) = s;
    T(3 * n + 1, 3 * n) = -s;
    T(3 * n + 1, 3 * n + 1) = c;
    T(3 * n + 2, 3 * n + 2) = 1.0;
  }
  k = T.transpose() * kl * T;
  m = T.transpose() * ml * T;
}

void quad_matrices(const double (&x)[4], const double (&y)[4], const Material& mat, bool lumped,
                   Matrix8& k, Matrix8& m) {
  Eigen::Matrix3d D;
  if (mat.plane_strain) {
    const double f = mat.E / ((1 + mat.nu) * (1 - 2 * mat.nu));
    D << 1 - mat.nu, mat.nu, 0, mat.nu, 1 - mat.nu, 0, 0, 0, 0.5 - mat.nu;
    D *= f;
  } else {
    const double f = mat.E / (1 - mat.nu * mat.nu);
    D << 1, mat.nu, 0, mat.nu, 1, 0, 0, 0, 0.5 * (1 - mat.nu);
    D *= f;
  }
  const double xi_n[4] = {-1, 1, 1, -1}, eta_n[4] = {-1, -1, 1, 1};
  auto jacobian = [&](double xi, double eta, double(&dn_dxi)[4], double(&dn_deta)[4]) {
    Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
    for (int a = 0; a < 4; ++a) {
      dn_dxi[a] = 0.25 * xi_n[a] * (1 + eta_n[a] * eta);
      dn_deta[a] = 0.25 * eta_n[a] * (1 + xi_n[a] * xi);
      J(0, 0) += dn_dxi[a] * x[a];
      J(0, 1) += dn_dxi[a] * y[a];
      J(1, 0) += dn_deta[a] * x[a];
      J(1, 1) += dn_deta[a] * y[a];
    }
    return J;
  };
  double d0x[4], d0e[4];
  const Eigen::Matrix2d J0 = jacobian(0, 0, d0x, d0e);
  const Eigen::Matrix2d J0inv = J0.inverse();
  const double det0 = J0.determinant();
  Eigen::Matrix<double, 12, 12> kfull = Eigen::Matrix<double, 12, 12>::Zero();
  m.setZero();
  const double g = 1.0 / std::sqrt(3.0);
  for (double xi : {-g, g})
    for (double eta : {-g, g}) {
      double dxi[4], deta[4];
      const Eigen::Matrix2d J = jacobian(xi, eta, dxi, deta);
      const double det = J.determinant();
      const Eigen::Matrix2d Jinv = J.inverse();
      Eigen::Matrix<double, 3, 12> B = Eigen::Matrix<double, 3, 12>::Zero();
      for (int a = 0; a < 4; ++a) {
        const double nx = Jinv(0, 0) * dxi[a] + Jinv(0, 1) * deta[a];
        const double ny = Jinv(1, 0) * dxi[a] + Jinv(1, 1) * deta[a];
        B(0, 2 * a) = nx;
        B(1, 2 * a + 1) = ny;
        B(2, 2 * a) = ny;
        B(2, 2 * a + 1) = nx;
      }
      // Incompatible modes 1 - xi^2 and 1 - eta^2, differentiated with the centre Jacobian and
      // scaled by det0 / det (Taylor's correction) so that the element passes the patch test.
      const double dm[2][2] = {{-2 * xi, 0}, {0, -2 * eta}};
      for (int q = 0; q < 2; ++q) {
        const double nx = (J0inv(0, 0) * dm[q][0] + J0inv(0, 1) * dm[q][1]) * det0 / det;
        const double ny = (J0inv(1, 0) * dm[q][0] + J0inv(1, 1) * dm[q][1]) * det0 / det;
        B(0, 8 + 2 * q) = nx;
        B(1, 8 + 2 * q + 1) = ny;
        B(2, 8 + 2 * q) = ny;
        B(2, 8 + 2 * q + 1) = nx;
      }
      kfull += B.transpose() * D * B * det;
      double N[4];
      for (int a = 0; a < 4; ++a) N[a] = 0.25 * (1 + xi_n[a] * xi) * (1 + eta_n[a] * eta);
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const double mab = mat.rho * N[a] * N[b] * det;
          m(2 * a, 2 * b) += mab;
          m(2 * a + 1, 2 * b + 1) += mab;
        }
    }
  // Static condensation of the internal modes.
  const Eigen::Matrix<double, 8, 8> kcc = kfull.topLeftCorner<8, 8>();
  const Eigen::Matrix<double, 8, 4> kci = kfull.topRightCorner<8, 4>();
  const Eigen::Matrix4d kii = kfull.bottomRightCorner<4, 4>();
  k = kcc - kci * kii.ldlt().solve(kci.transpose());
  if (lumped) {  // row sums onto the diagonal
    for (int r = 0; r < 8; ++r) {
      const double sum = m.row(r).sum();
      m.row(r).setZero();
      m(r, r) = sum;
    }
  }
}

}  // namespace mpsfem::fem

namespace mpsfem::fem {

std::array<double, 2> frame_section_forces(double x1, double y1, double x2, double y2, double t,
                                           const Material& mat,
                                           const Eigen::Matrix<double, 6, 1>& d) {
  const double L = std::hypot(x2 - x1, y2 - y1), c = (x2 - x1) / L, s = (y2 - y1) / L;
  auto local = [&](int n, int k) {  // axial, transverse, rotation at node n
    const double u = d[3 * n], v = d[3 * n + 1];
    return k == 0 ? c * u + s * v : k == 1 ? -s * u + c * v : d[3 * n + 2];
  };
  const double EA = mat.E * t, EI = mat.E * t * t * t / 12.0;
  const double N = EA / L * (local(1, 0) - local(0, 0));
  // Curvature at mid-span of the cubic: (theta2 - theta1) / L.
  const double M = EI / L * (local(1, 2) - local(0, 2));
  return {N, M};
}

double quad_von_mises(const double (&x)[4], const double (&y)[4], const Material& mat,
                      const Eigen::Matrix<double, 8, 1>& d) {
  const double xi_n[4] = {-1, 1, 1, -1}, eta_n[4] = {-1, -1, 1, 1};
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
  double dxi[4], deta[4];
  for (int a = 0; a < 4; ++a) {
    dxi[a] = 0.25 * xi_n[a];
    deta[a] = 0.25 * eta_n[a];
    J(0, 0) += dxi[a] * x[a];
    J(0, 1) += dxi[a] * y[a];
    J(1, 0) += deta[a] * x[a];
    J(1, 1) += deta[a] * y[a];
  }
  const Eigen::Matrix2d Ji = J.inverse();
  double exx = 0, eyy = 0, gxy = 0;
  for (int a = 0; a < 4; ++a) {
    const double nx = Ji(0, 0) * dxi[a] + Ji(0, 1) * deta[a],
                 ny = Ji(1, 0) * dxi[a] + Ji(1, 1) * deta[a];
    exx += nx * d[2 * a];
    eyy += ny * d[2 * a + 1];
    gxy += ny * d[2 * a] + nx * d[2 * a + 1];
  }
  const double nu = mat.nu;
  double sxx, syy, szz;
  if (mat.plane_strain) {
    const double f = mat.E / ((1 + nu) * (1 - 2 * nu));
    sxx = f * ((1 - nu) * exx + nu * eyy);
    syy = f * (nu * exx + (1 - nu) * eyy);
    szz = nu * (sxx + syy);
  } else {
    const double f = mat.E / (1 - nu * nu);
    sxx = f * (exx + nu * eyy);
    syy = f * (nu * exx + eyy);
    szz = 0.0;
  }
  const double txy = mat.E / (2 * (1 + nu)) * gxy;
  return std::sqrt(
      0.5 * ((sxx - syy) * (sxx - syy) + (syy - szz) * (syy - szz) + (szz - sxx) * (szz - sxx)) +
      3 * txy * txy);
}

}  // namespace mpsfem::fem
