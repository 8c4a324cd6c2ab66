#include "structure_fem/newmark.hpp"

#include "common/error.hpp"

namespace mpsfem::fem {

namespace {

SparseMatrix restrict_matrix(const SparseMatrix& a, const std::vector<int>& free, int n) {
  std::vector<int> index(n, -1);
  for (std::size_t i = 0; i < free.size(); ++i) index[free[i]] = static_cast<int>(i);
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < a.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(a, c); it; ++it)
      if (index[it.row()] >= 0 && index[it.col()] >= 0)
        t.emplace_back(index[it.row()], index[it.col()], it.value());
  SparseMatrix r(free.size(), free.size());
  r.setFromTriplets(t.begin(), t.end());
  return r;
}

}  // namespace

Newmark::Newmark(const Model& model, const Eigen::VectorXd* initial_velocity) : model_(model) {
  const int n = model.mesh().dofs();
  k_ = restrict_matrix(model.stiffness(), model.free_dofs(), n);
  m_ = restrict_matrix(model.mass(), model.free_dofs(), n);
  c_ = model.rayleigh_mass() * m_ + model.rayleigh_stiffness() * k_;  // Eq. 13
  y_ = v_ = a_ = Eigen::VectorXd::Zero(k_.rows());
  if (initial_velocity) v_ = restrict(*initial_velocity);
}

Eigen::VectorXd Newmark::restrict(const Eigen::VectorXd& full) const {
  Eigen::VectorXd r(model_.free_dofs().size());
  for (std::size_t i = 0; i < model_.free_dofs().size(); ++i) r[i] = full[model_.free_dofs()[i]];
  return r;
}

Eigen::VectorXd Newmark::expand(const Eigen::VectorXd& reduced) const {
  Eigen::VectorXd full = Eigen::VectorXd::Zero(model_.mesh().dofs());
  for (std::size_t i = 0; i < model_.free_dofs().size(); ++i)
    full[model_.free_dofs()[i]] = reduced[i];
  return full;
}

void Newmark::step(double dt, const Eigen::VectorXd& load) {
  constexpr double beta = 0.25, gamma = 0.5;
  const double a0 = 1.0 / (beta * dt * dt), a1 = gamma / (beta * dt), a2 = 1.0 / (beta * dt);
  const double a3 = 1.0 / (2.0 * beta) - 1.0, a4 = gamma / beta - 1.0,
               a5 = dt / 2.0 * (gamma / beta - 2.0);
  const double a6 = dt * (1.0 - gamma), a7 = gamma * dt;
  const Eigen::VectorXd f = restrict(load);
  if (!started_) {  // Eq. 12 at t = 0 with the first load: the initial acceleration
    Eigen::CholmodDecomposition<SparseMatrix> mass(m_);
    a_ = mass.solve(f - k_ * y_ - c_ * v_);
    started_ = true;
  }
  if (dt != factored_dt_) {  // Eq. 17
    const SparseMatrix effective = k_ + a0 * m_ + a1 * c_;
    effective_.compute(effective);
    if (effective_.info() != Eigen::Success)
      throw UserError("structure: effective stiffness is not positive definite");
    factored_dt_ = dt;
  }
  rhs_ = f + m_ * (a0 * y_ + a2 * v_ + a3 * a_) + c_ * (a1 * y_ + a4 * v_ + a5 * a_);  // Eq. 18
  const Eigen::VectorXd y_new = effective_.solve(rhs_);                                // Eq. 16
  const Eigen::VectorXd a_new = a0 * (y_new - y_) - a2 * v_ - a3 * a_;
  v_ += a6 * a_ + a7 * a_new;  // Eq. 14
  y_ = y_new;                  // Eq. 15 in the form solved above
  a_ = a_new;
}

double Newmark::energy() const {
  return 0.5 * v_.dot(m_ * v_) + 0.5 * y_.dot(k_ * y_);
}

Eigen::VectorXd solve_static(const Model& model, const Eigen::VectorXd& load) {
  const int n = model.mesh().dofs();
  if (model.mesh().fixed_dofs.empty())
    throw UserError(
        "static analysis needs supports: the stiffness of a free structure is singular");
  const SparseMatrix k = restrict_matrix(model.stiffness(), model.free_dofs(), n);
  Eigen::CholmodDecomposition<SparseMatrix> chol(k);
  if (chol.info() != Eigen::Success)
    throw UserError("static analysis: the stiffness matrix is singular");
  Eigen::VectorXd r(model.free_dofs().size());
  for (std::size_t i = 0; i < model.free_dofs().size(); ++i) r[i] = load[model.free_dofs()[i]];
  const Eigen::VectorXd y = chol.solve(r);
  Eigen::VectorXd full = Eigen::VectorXd::Zero(n);
  for (std::size_t i = 0; i < model.free_dofs().size(); ++i) full[model.free_dofs()[i]] = y[i];
  return full;
}

}  // namespace mpsfem::fem
