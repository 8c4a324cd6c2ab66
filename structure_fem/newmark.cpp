#include "structure_fem/newmark.hpp"

#include <algorithm>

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
  publish();
}

void Newmark::restrict_into(const Eigen::VectorXd& full, Eigen::VectorXd& reduced) const {
  reduced.resize(model_.free_dofs().size());
  for (std::size_t i = 0; i < model_.free_dofs().size(); ++i)
    reduced[i] = full[model_.free_dofs()[i]];
}

void Newmark::publish() {
  y_full_.setZero(model_.mesh().dofs());
  v_full_.setZero(model_.mesh().dofs());
  for (std::size_t i = 0; i < model_.free_dofs().size(); ++i) {
    y_full_[model_.free_dofs()[i]] = y_[i];
    v_full_[model_.free_dofs()[i]] = v_[i];
  }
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
  const double beta = model_.newmark_beta(), gamma = model_.newmark_gamma();
  const double a0 = 1.0 / (beta * dt * dt), a1 = gamma / (beta * dt), a2 = 1.0 / (beta * dt);
  const double a3 = 1.0 / (2.0 * beta) - 1.0, a4 = gamma / beta - 1.0,
               a5 = dt / 2.0 * (gamma / beta - 2.0);
  const double a6 = dt * (1.0 - gamma), a7 = gamma * dt;
  restrict_into(load, f_);
  const Eigen::VectorXd& f = f_;
  if (!started_) {  // Eq. 12 at t = 0 with the first load: the initial acceleration
    Eigen::VectorXd internal;
    model_.internal_force(expand(y_), internal, nullptr);
    Eigen::CholmodDecomposition<SparseMatrix> mass(m_);
    a_ = mass.solve(f - restrict(internal) - c_ * v_);
    started_ = true;
  }
  if (model_.corotational()) {
    step_nonlinear(dt, f);
    publish();
    return;
  }
  if (dt != factored_dt_) {  // Eq. 17
    const SparseMatrix effective = k_ + a0 * m_ + a1 * c_;
    effective_.compute(effective);
    if (effective_.info() != Eigen::Success)
      throw UserError("structure: effective stiffness is not positive definite");
    factored_dt_ = dt;
  }
  rhs_.noalias() =
      f + m_ * (a0 * y_ + a2 * v_ + a3 * a_) + c_ * (a1 * y_ + a4 * v_ + a5 * a_);  // Eq. 18
  y_new_ = effective_.solve(rhs_);                                                  // Eq. 16
  a_new_ = a0 * (y_new_ - y_) - a2 * v_ - a3 * a_;
  v_ += a6 * a_ + a7 * a_new_;  // Eq. 14
  y_.swap(y_new_);              // Eq. 15 in the form solved above
  a_.swap(a_new_);
  publish();
}

void Newmark::step_nonlinear(double dt, const Eigen::VectorXd& f) {
  // Eqs. 14-15 with the internal force f(y) in place of K y: Newton on the residual
  // r(y) = F - M a(y) - C v(y) - f(y), Jacobian K_t + a0 M + a1 C.
  const double beta = model_.newmark_beta(), gamma = model_.newmark_gamma();
  const double a0 = 1.0 / (beta * dt * dt), a1 = gamma / (beta * dt), a2 = 1.0 / (beta * dt);
  const double a3 = 1.0 / (2.0 * beta) - 1.0, a6 = dt * (1.0 - gamma), a7 = gamma * dt;
  Eigen::VectorXd y = y_, a, v, internal;
  SparseMatrix tangent;
  bool converged = false;
  for (int it = 0;; ++it) {
    a = a0 * (y - y_) - a2 * v_ - a3 * a_;
    v = v_ + a6 * a_ + a7 * a;
    if (converged) break;
    model_.internal_force(expand(y), internal, &tangent);
    const Eigen::VectorXd fi = restrict(internal);
    const Eigen::VectorXd r = f - m_ * a - c_ * v - fi;
    const double scale = std::max({f.norm(), fi.norm(), (m_ * a).norm(), 1e-30});
    if (r.norm() <= model_.newton_tolerance() * scale) break;
    if (it == model_.newton_max_iterations())
      throw UserError(
          "structure: Newton iterations of the co-rotational step did not converge (residual " +
          std::to_string(r.norm() / scale) + ")");
    const SparseMatrix jacobian =
        restrict_matrix(tangent, model_.free_dofs(), model_.mesh().dofs()) + a0 * m_ + a1 * c_;
    effective_.compute(jacobian);
    if (effective_.info() != Eigen::Success)
      throw UserError("structure: co-rotational tangent is not positive definite");
    const Eigen::VectorXd dy = effective_.solve(r);
    y += dy;
    // The residual of a stiff mesh can sit at its round-off floor above the tolerance: an
    // update at the round-off level of the coordinates ends the iterations as well.
    converged =
        dy.cwiseAbs().maxCoeff() <= 1e-12 * (model_.length_scale() + y.cwiseAbs().maxCoeff());
  }
  factored_dt_ = 0.0;  // the factorization now holds a tangent
  y_ = y;
  v_ = v;
  a_ = a;
}
void Newmark::keep(State& s) const {
  s.y = y_;
  s.v = v_;
  s.a = a_;
  s.started = started_;
}

void Newmark::restore(const State& s) {
  y_ = s.y;
  v_ = s.v;
  a_ = s.a;
  started_ = s.started;
  publish();
}

void Newmark::save(CheckpointWriter& w) const {
  w.put("y", std::span<const double>(y_.data(), y_.size()));
  w.put("v", std::span<const double>(v_.data(), v_.size()));
  w.put("a", std::span<const double>(a_.data(), a_.size()));
  w.put("started", started_ ? 1.0 : 0.0);
}

void Newmark::load(const CheckpointReader& r) {
  const auto dofs = static_cast<std::size_t>(y_.size());  // as many as the case builds
  const auto y = r.get("y", dofs), v = r.get("v", dofs), a = r.get("a", dofs);
  y_ = Eigen::Map<const Eigen::VectorXd>(y.data(), y.size());
  v_ = Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
  a_ = Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
  started_ = r.scalar("started") != 0.0;
  publish();
}

double Newmark::energy() const {
  return 0.5 * v_.dot(m_ * v_) + 0.5 * y_.dot(k_ * y_);
}

Eigen::VectorXd solve_static(const Model& model, const Eigen::VectorXd& load) {
  const int n = model.mesh().dofs();
  if (model.mesh().fixed_dofs.empty())
    throw UserError(
        "static analysis needs supports: the stiffness of a free structure is singular");
  const std::vector<int>& free = model.free_dofs();
  auto restrict_vector = [&](const Eigen::VectorXd& full) {
    Eigen::VectorXd r(free.size());
    for (std::size_t i = 0; i < free.size(); ++i) r[i] = full[free[i]];
    return r;
  };
  Eigen::VectorXd full = Eigen::VectorXd::Zero(n), internal;
  SparseMatrix tangent;
  Eigen::CholmodDecomposition<SparseMatrix> chol;
  // The linear model in one solve; the co-rotational one by load increments, Newton in each.
  const int increments = model.corotational() ? model.load_steps() : 1;
  for (int inc = 1; inc <= increments; ++inc) {
    const Eigen::VectorXd f = restrict_vector(load) * (static_cast<double>(inc) / increments);
    for (int it = 0;; ++it) {
      model.internal_force(full, internal, &tangent);
      const Eigen::VectorXd r = f - restrict_vector(internal);
      if (it > 0 && r.norm() <= model.newton_tolerance() * std::max(f.norm(), 1e-30)) break;
      if (it > model.newton_max_iterations())
        throw UserError("static analysis: Newton iterations did not converge at load step " +
                        std::to_string(inc));
      chol.compute(restrict_matrix(tangent, free, n));
      if (chol.info() != Eigen::Success)
        throw UserError("static analysis: the stiffness matrix is singular");
      const Eigen::VectorXd dy = chol.solve(r);
      for (std::size_t i = 0; i < free.size(); ++i) full[free[i]] += dy[i];
      if (!model.corotational()) break;
    }
  }
  return full;
}

}  // namespace mpsfem::fem
