#include "coupler/scheme/implicit_scheme.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/error.hpp"

namespace mpsfem::scheme {

namespace {

// |a - b| / |b - base| over the values (base 0 when null), 0 when a = b.
double relative(std::span<const double> a, std::span<const double> b, const double* base) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double change = b[i] - (base ? base[i] : 0.0);
    num += (a[i] - b[i]) * (a[i] - b[i]);
    den += change * change;
  }
  if (num == 0.0) return 0.0;
  return den > 0.0 ? std::sqrt(num / den) : std::numeric_limits<double>::infinity();
}

}  // namespace

ImplicitScheme::ImplicitScheme(const config::Case& cfg, transport::Session& session,
                               const std::string& output_dir)
    : CouplingScheme(cfg, session, output_dir),
      settings_(cfg.coupling().implicit()),
      acceleration_(acceleration::make(settings_)) {
  const std::size_t n = static_cast<std::size_t>(mapping_->nodes()) * dim_;
  for (auto* v : {&start_d_, &start_v_, &d_, &v_}) v->resize(n);
  for (auto* v : {&x_, &x_tilde_, &next_}) v->resize(2 * n);
}

void ImplicitScheme::announce(unsigned long step, unsigned iteration, bool repeat,
                              double residual) {
  wire::Convergence& c = *convergence_.mutable_convergence();
  c.set_step(step);
  c.set_iteration(iteration);
  c.set_repeat(repeat);
  c.set_residual(residual);
  session_.send(wire::FLUID, convergence_);
  session_.send(wire::STRUCTURE, convergence_);
}

void ImplicitScheme::save_state(CheckpointWriter& w) const {
  acceleration_->save(w);
  w.put("last_velocity", last_v_);
  w.put("last_dt", last_dt_);
}

void ImplicitScheme::restore(const CheckpointReader& r) {
  acceleration_->restore(r, x_.size());
  // None before the first step, else a velocity per structure node and the step's dt.
  last_v_ = r.get("last_velocity");
  if (!last_v_.empty() && last_v_.size() != start_v_.size())
    r.refuse("last_velocity", std::to_string(last_v_.size()) + " values where " +
                                  std::to_string(start_v_.size()) + " are expected");
  last_dt_ = r.scalar("last_dt");
  if (!last_v_.empty() && !(last_dt_ > 0.0))
    r.refuse("last_dt", "a step of " + std::to_string(last_dt_) + " s");
}

CouplingScheme::Outcome ImplicitScheme::couple(unsigned long step, double time, double dt) {
  const std::size_t n = d_.size();
  {
    const wire::InterfaceState& s = receive_structure_state();
    std::copy(s.displacement().begin(), s.displacement().end(), start_d_.begin());
    std::copy(s.velocity().begin(), s.velocity().end(), start_v_.begin());
  }
  // The predictor: d_n + dt v_n + dt^2 a_n / 2 and v_n + dt a_n, a_n the last step's change of
  // velocity over its dt (2.67 iterations a step instead of 2.96 with v_n alone at the coarse
  // half-buoyant entry: docs/performance.md).
  const bool accelerating = !last_v_.empty();
  for (std::size_t i = 0; i < n; ++i) {
    const double a = accelerating ? (start_v_[i] - last_v_[i]) / last_dt_ : 0.0;
    d_[i] = start_d_[i] + dt * start_v_[i] + 0.5 * dt * dt * a;
    v_[i] = start_v_[i] + dt * a;
  }
  last_v_ = start_v_;
  last_dt_ = dt;
  const double tolerance = settings_.tolerance();
  const unsigned max_iterations = static_cast<unsigned>(settings_.max_iterations());
  for (unsigned k = 0;; ++k) {
    send_fluid_state(step, time + dt, k, d_, v_);
    const Forces f = pass_load(step, time, k);
    const wire::InterfaceState& e = receive_structure_state();
    if (e.step() != step || e.iteration() != k)
      throw transport::PeerFailure(wire::STRUCTURE,
                                   "structure sent its state of step " + std::to_string(e.step()) +
                                       ", iteration " + std::to_string(e.iteration()) +
                                       " where the coupler is at step " + std::to_string(step) +
                                       ", iteration " + std::to_string(k));
    for (std::size_t i = 0; i < n; ++i) {
      x_[i] = (d_[i] - start_d_[i]) / dt;
      x_[n + i] = v_[i];
      x_tilde_[i] = (e.displacement(i) - start_d_[i]) / dt;
      x_tilde_[n + i] = e.velocity(i);
    }
    // A NaN would pass on to the fluid and into the acceleration's model.
    if (!std::all_of(x_tilde_.begin(), x_tilde_.end(), [](double v) { return std::isfinite(v); }))
      throw transport::PeerFailure(wire::STRUCTURE, "structure sent a non-finite state at step " +
                                                        std::to_string(step) + ", iteration " +
                                                        std::to_string(k));
    const std::span<const double> x(x_), xt(x_tilde_);
    // Displacement over its increment in the step, velocity over its change in the step.
    const double residual = std::max(relative(x.first(n), xt.first(n), nullptr),
                                     relative(x.last(n), xt.last(n), start_v_.data()));
    const bool converged = residual <= tolerance;
    const bool at_limit = !converged && k + 1 >= max_iterations;
    if (at_limit) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "coupling step %lu (t = %.6g s) did not converge in %u iterations: "
                    "residual %.3g above coupling.implicit.tolerance %.3g",
                    step, time, max_iterations, residual, tolerance);
      if (settings_.at_limit() == config::ImplicitCoupling::STOP)
        throw UserError(std::string(line) + " (coupling.implicit.at_limit: STOP)");
      if (unconverged_++ % 100 == 0)
        std::fprintf(stderr, "coupler: warning: %s; going on (%lu such steps so far)\n", line,
                     unconverged_);
    }
    const bool repeat = !converged && !at_limit;
    announce(step, k, repeat, residual);
    if (!repeat) {
      acceleration_->end_step();
      return {f, k + 1, residual};
    }
    acceleration_->next(x_, x_tilde_, next_);
    for (std::size_t i = 0; i < n; ++i) {
      d_[i] = start_d_[i] + dt * next_[i];
      v_[i] = next_[n + i];
    }
  }
}

}  // namespace mpsfem::scheme
