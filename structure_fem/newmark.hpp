#pragma once
// Newmark's scheme (Eqs. 14-19; average acceleration, beta = 1/4 and gamma = 1/2, unless the
// case sets fem.newmark_gamma) on the free degrees of freedom. The effective stiffness of
// Eq. 17 is factorized by CHOLMOD once per step size and reused.
#include <Eigen/CholmodSupport>
#include <memory>

#include "common/checkpoint.hpp"
#include "structure_fem/model.hpp"

namespace mpsfem::fem {

class Newmark {
 public:
  // Starts at rest, or with the given full-size initial velocity.
  explicit Newmark(const Model& model, const Eigen::VectorXd* initial_velocity = nullptr);
  // Advances by dt under the load F at the end of the step (full-size vector).
  void step(double dt, const Eigen::VectorXd& load);

  // Full-size displacement, velocity and acceleration (zero on fixed degrees of freedom).
  const Eigen::VectorXd& displacement() const { return y_full_; }
  const Eigen::VectorXd& velocity() const { return v_full_; }
  Eigen::VectorXd acceleration() const { return expand(a_); }
  // The state at a step boundary, for an implicit coupling step to return to, bit for bit.
  struct State {
    Eigen::VectorXd y, v, a;
    bool started = false;
  };
  void keep(State& s) const;
  void restore(const State& s);
  // Restart files: the Newmark vectors and whether the first load has come.
  void save(CheckpointWriter& w) const;
  void load(const CheckpointReader& r);

  // Kinetic plus strain energy.
  double energy() const;

 private:
  void step_nonlinear(double dt, const Eigen::VectorXd& load);
  Eigen::VectorXd restrict(const Eigen::VectorXd& full) const;
  void restrict_into(const Eigen::VectorXd& full, Eigen::VectorXd& reduced) const;
  void publish();  // refreshes the full-size views after a step
  Eigen::VectorXd expand(const Eigen::VectorXd& reduced) const;

  const Model& model_;
  SparseMatrix k_, m_, c_;  // on the free degrees of freedom
  Eigen::CholmodDecomposition<SparseMatrix> effective_;
  double factored_dt_ = 0.0;
  Eigen::VectorXd y_, v_, a_, rhs_, f_, y_new_, a_new_;  // reduced; kept to avoid allocation
  Eigen::VectorXd y_full_, v_full_;
  bool started_ = false;
};

// Solves the static problem K y = F; throws UserError when supports leave K singular.
Eigen::VectorXd solve_static(const Model& model, const Eigen::VectorXd& load);

}  // namespace mpsfem::fem
