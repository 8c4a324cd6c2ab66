#pragma once
// Element matrices per unit depth, in global coordinates.
#include <Eigen/Dense>
#include <array>

namespace mpsfem::fem {

struct Material {
  double E;  // Young's modulus, already E / (1 - nu^2) for frames in plane strain
  double nu;
  double rho;
  bool plane_strain;
};

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix8 = Eigen::Matrix<double, 8, 8>;

// Euler-Bernoulli frame of cross-section t x 1 (A = t, I = t^3 / 12), dofs (u, v, theta) x 2.
void frame_matrices(double x1, double y1, double x2, double y2, double t, const Material& mat,
                    bool lumped, Matrix6& k, Matrix6& m);

// 4-node quadrilateral with Wilson-Taylor incompatible modes (condensed out), so that one
// element through a thin wall bends without shear locking; dofs (u, v) x 4.
void quad_matrices(const double (&x)[4], const double (&y)[4], const Material& mat, bool lumped,
                   Matrix8& k, Matrix8& m);

// Axial force N (tension positive) and mid-span bending moment of a linear frame element under
// global end displacements d.
std::array<double, 2> frame_section_forces(double x1, double y1, double x2, double y2, double t,
                                           const Material& mat,
                                           const Eigen::Matrix<double, 6, 1>& d);

// Von Mises stress at the centre of a quadrilateral (where the incompatible modes vanish).
double quad_von_mises(const double (&x)[4], const double (&y)[4], const Material& mat,
                      const Eigen::Matrix<double, 8, 1>& d);

}  // namespace mpsfem::fem
