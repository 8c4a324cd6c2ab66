#pragma once
// The frame of the test-only fluid participants: interface points every l0 on the body's circle
// (offset from the structure's nodes, as fluid_mps places its wall particles), run by the
// participant driver, and the runaway limit fluid.max_velocity (when set) as fluid_mps has it.
// A law turns each interface state into pressures: law.pressure(state, time_of_state, x0,
// normals, pressure), and law.accept() when the coupler takes the step.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "common/case_loader.hpp"
#include "common/checkpoint.hpp"
#include "common/cli.hpp"
#include "common/error.hpp"
#include "coupler/adapter/driver.hpp"

namespace mpsfem::testing {

template <class Law>
class StandinFluid final : public adapter::FluidSolver {
 public:
  StandinFluid(const config::Case& cfg, const adapter::Participant& p, Law& law,
               const std::vector<double>& x0, const std::vector<double>& normals)
      : cfg_(cfg), p_(p), law_(law), x0_(x0), normals_(normals), pressure_(normals.size() / 2) {}
  double stable_dt() const override {
    return cfg_.fluid().fixed_dt() > 0 ? cfg_.fluid().fixed_dt() : cfg_.coupling().max_dt();
  }
  // A stand-in has no state beyond its clock (and the law's, which the coupler's verdict moves).
  void keep_step_start() override {}
  void return_to_step_start() override {}
  void save(CheckpointWriter&) const override {}
  void load(const CheckpointReader&) override {}
  void step(const adapter::Motion& s, double lead, double /*dt*/) override {
    const double speed = cfg_.fluid().max_velocity();
    for (std::size_t i = 0; speed > 0.0 && i < pressure_.size(); ++i)
      if (std::hypot(s.velocity[2 * i], s.velocity[2 * i + 1]) > speed)
        throw UserError("interface point " + std::to_string(i) + " moves above the runaway limit " +
                        std::to_string(speed) + " m/s at t = " + std::to_string(p_.time()) + " s");
    law_.pressure(s, p_.time() + lead, x0_, normals_, pressure_);
  }
  std::span<const double> pressure() const override { return pressure_; }
  std::span<const double> total_force() const override { return {}; }
  void step_taken(double, double) override { law_.accept(); }

 private:
  const config::Case& cfg_;
  const adapter::Participant& p_;
  Law& law_;
  const std::vector<double>&x0_, &normals_;
  std::vector<double> pressure_;
};

template <class Law>
int run_standin(const CommandLine& cl, const config::Case& cfg, const char* name, Law& law) {
  const config::Circle& c = cfg.body().circle();
  const double l0 = cfg.fluid().l0();
  const int n = static_cast<int>(std::lround(2.0 * std::numbers::pi * c.radius() / l0));
  std::vector<double> x0, normals, areas;
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * std::numbers::pi * (i + 0.5) / n;
    x0.insert(x0.end(), {c.center().x() + c.radius() * std::cos(phi),
                         c.center().y() + c.radius() * std::sin(phi)});
    normals.insert(normals.end(), {std::cos(phi), std::sin(phi)});
    areas.push_back(2.0 * std::numbers::pi * c.radius() / n);
  }
  const config::Coupling& k = cfg.coupling();
  adapter::Participant p(adapter::Role::Fluid, name, coupling_address(cl, k),
                         {k.heartbeat_interval(), k.participant_timeout(), k.connect_timeout()});
  StandinFluid<Law> fluid(cfg, p, law, x0, normals);
  try {
    const adapter::Start start =
        adapter::restart(fluid, adapter::Role::Fluid, cl.restart_dir, cl.restart_step);
    p.initialize({2, x0, normals, areas, {}, l0});
    adapter::run(p, fluid, start, cl.output_dir);
  } catch (const std::exception& e) {
    p.fail(e.what());
    throw;
  }
  return 0;
}

}  // namespace mpsfem::testing
