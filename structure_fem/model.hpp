#pragma once
// The assembled linear model M y'' + C y' + K y = F (Eq. 12) on the mesh, with Rayleigh damping
// C = b1 M + b2 K (Eq. 13), the loads the coupler's pressures produce, and the stable step of
// Eqs. 21-22.
#include <Eigen/SparseCore>
#include <array>
#include <span>
#include <vector>

#include "case.pb.h"
#include "structure_fem/mesh.hpp"

namespace mpsfem::fem {

using SparseMatrix = Eigen::SparseMatrix<double>;

class Model {
 public:
  explicit Model(const config::Case& cfg);

  const Mesh& mesh() const { return mesh_; }
  const SparseMatrix& stiffness() const { return k_; }
  const SparseMatrix& mass() const { return m_; }
  double rayleigh_mass() const { return b1_; }
  double rayleigh_stiffness() const { return b2_; }
  // Degrees of freedom not fixed by a support, in order.
  const std::vector<int>& free_dofs() const { return free_; }

  // M g: gravity as consistent nodal forces.
  const Eigen::VectorXd& gravity_load() const { return gravity_; }
  // Displacement and velocity of the interface points at the nodal state (y, v): a frame's
  // point turns with its node, by the full rotation in the co-rotational model.
  void interface_motion(const Eigen::VectorXd& y, const Eigen::VectorXd& v,
                        std::span<double> displacement, std::span<double> velocity) const;
  // Consistent forces of pressures at the interface points (linear along each wetted segment),
  // added to f; the co-rotational model takes the segments where y puts them (follower load).
  void add_pressure_load(std::span<const double> pressure, const Eigen::VectorXd& y,
                         Eigen::VectorXd& f) const;
  // Forces on the interface points (conservative transfer), added to f.
  void add_point_forces(std::span<const double> forces, const Eigen::VectorXd& y,
                        Eigen::VectorXd& f) const;
  // Eqs. 21-22: L_min / C_s with the dilatational wave speed C_s.
  double stable_dt() const;

  // Internal forces at displacement y and, when asked, their tangent: K y and K for the linear
  // model, the co-rotational frames otherwise.
  bool corotational() const { return f_.corotational(); }
  void internal_force(const Eigen::VectorXd& y, Eigen::VectorXd& force,
                      SparseMatrix* tangent) const;
  // Per element: axial force and bending moment (frames), or von Mises stress (plane elements).
  void element_results(const Eigen::VectorXd& y, std::vector<double>& first,
                       std::vector<double>& second) const;
  double length_scale() const { return length_scale_; }  // largest extent of the mesh
  double newton_tolerance() const { return f_.newton_tolerance(); }
  // Newmark's gamma (Eq. 14) and the beta that goes with it, (gamma + 1/2)^2 / 4: unconditionally
  // stable, with the family's strongest damping of the highest frequencies for that gamma
  // (gamma = 1/2, beta = 1/4: the paper's average acceleration, no numerical damping).
  double newmark_gamma() const { return f_.newmark_gamma(); }
  double newmark_beta() const {
    return 0.25 * (f_.newmark_gamma() + 0.5) * (f_.newmark_gamma() + 0.5);
  }
  int newton_max_iterations() const { return f_.newton_max_iterations(); }
  int load_steps() const { return f_.load_steps(); }

 private:
  // Offset of interface point p from its node at the state y (turned with a frame node).
  std::array<double, 2> offset(std::size_t p, const Eigen::VectorXd& y) const;

  const config::FemStructure f_;  // a copy: the model may outlive the case it came from
  Mesh mesh_;
  SparseMatrix k_, m_;
  double b1_ = 0.0, b2_ = 0.0;
  std::vector<int> free_;
  mutable std::vector<double> point_force_;  // workspace of add_pressure_load
  Eigen::VectorXd gravity_;
  double frame_modulus_ = 0.0;  // E, or E / (1 - nu^2) in plane strain
  bool plane_strain_ = true;
  double length_scale_ = 0.0;
};

}  // namespace mpsfem::fem
