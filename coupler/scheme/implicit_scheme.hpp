#pragma once
// Implicit (strongly coupled) partitioned scheme, serial: each step is iterated until the
// interface converges, in the manner of preCICE's serial-implicit scheme.
//   1. the structure sends its interface state at t_n once; the first iterate of the end-of-step
//      motion is that state carried on to second order, with the acceleration of the last step
//      (its change of velocity over its dt; none at the first step);
//   2. iteration k: the iterate (displacement and velocity at t_n+1, per structure node) goes to
//      the fluid (Eq. 27), which advances from t_n and returns its load; the load goes to the
//      structure (Eq. 26 or conservative), which advances from t_n and returns its state at
//      t_n+1, H(x_k);
//   3. converged when the relative residual H(x_k) - x_k of displacement and velocity (each over
//      its change in the step) is below coupling.implicit.tolerance; else both participants
//      roll back to t_n and the accelerated next iterate (acceleration/) is tried. The load is
//      a function of the iterate, so a converged iterate carries a converged load; measuring
//      the load's change as well would cost one more iteration every step.
// The accelerated quantity is the structure's end-of-step interface motion, displacement and
// velocity, with the displacement as its increment over dt (a velocity, so that the two parts
// weigh alike): it is what the fluid needs to place and move the body, and it is smooth where
// the fluid's pressure is not.
#include "coupler/acceleration/acceleration.hpp"
#include "coupler/scheme/coupling_scheme.hpp"

namespace mpsfem::scheme {

class ImplicitScheme final : public CouplingScheme {
 public:
  ImplicitScheme(const config::Case& cfg, transport::Session& session,
                 const std::string& output_dir);

 private:
  Outcome couple(unsigned long step, double time, double dt) override;
  bool implicit() const override { return true; }
  void save_state(CheckpointWriter& w) const override;
  void restore(const CheckpointReader& r) override;
  // Tells both participants whether to repeat the step.
  void announce(unsigned long step, unsigned iteration, bool repeat, double residual);

  const config::ImplicitCoupling& settings_;
  std::unique_ptr<acceleration::Acceleration> acceleration_;
  std::vector<double> start_d_, start_v_;   // the structure's state at t_n, per node
  std::vector<double> last_v_;              // its velocity at t_n-1 (empty before a step)
  double last_dt_ = 0.0;                    // t_n - t_n-1
  std::vector<double> d_, v_;               // the iterate sent to the fluid
  std::vector<double> x_, x_tilde_, next_;  // iterates as accelerated: [(d - d_n) / dt, v]
  wire::Envelope convergence_;
  unsigned long unconverged_ = 0;  // steps that reached max_iterations
};

}  // namespace mpsfem::scheme
