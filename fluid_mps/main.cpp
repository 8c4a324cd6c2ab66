// fluid_mps: the MPS fluid solver, standalone (scenes without a structure) or as the fluid
// participant of the coupler.
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

#include "common/case_loader.hpp"
#include "common/checkpoint.hpp"
#include "common/cli.hpp"
#include "common/clock.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/step_size.hpp"
#include "coupler/adapter/driver.hpp"
#include "fluid_mps/output.hpp"

namespace {

using namespace mpsfem;

class Progress {
 public:
  void report(const mps::Solver& s, double dt, double end_time) {
    const double wall = wall_seconds();
    if (wall - last_ < 2.0) return;
    last_ = wall;
    std::fprintf(stderr, "fluid_mps: t = %.5f / %.3f s, step %lu, dt = %.3g s, PPE %d iterations\n",
                 s.time(), end_time, s.steps(), dt, s.ppe_stats().iterations);
  }

 private:
  double last_ = wall_seconds();
};

// The scene's memory before any of it is allocated: 2 kB per particle (1.3 kB measured at 4k and
// 13k particles, peak resident, with the PPE's multigrid hierarchy) and 32 MB for the process.
void refuse_what_cannot_fit(const config::Case& cfg, const std::string& file) {
  const double particles = mps::estimated_particles(cfg);
  const double bytes = 2048.0 * particles + 32e6;
  const double memory =
      static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
  if (bytes > memory) {
    char line[256];
    std::snprintf(line, sizeof line,
                  ": fluid.l0 = %g: about %.3g particles, %.3g GB, more than this machine's "
                  "%.3g GB of memory",
                  cfg.fluid().l0(), particles, bytes / 1e9, memory / 1e9);
    throw UserError(file + line);
  }
}

// fluid_mps as the coupler's fluid participant (coupler/adapter/driver.hpp).
class CoupledFluid final : public adapter::FluidSolver {
 public:
  CoupledFluid(mps::Solver& solver, mps::Output& output, std::function<void(double)> step_output)
      : solver_(solver),
        output_(output),
        step_output_(std::move(step_output)),
        pressure_(solver.scene().interface_count) {}

  double stable_dt() const override { return solver_.stable_dt(); }
  // Every step keeps its start (Solver::set_repeatable).
  void keep_step_start() override {}
  void return_to_step_start() override { solver_.repeat_step(); }
  void save(CheckpointWriter& w) const override { solver_.save(w); }
  void load(const CheckpointReader& r) override { solver_.load(r); }
  void begin() override { output_.snapshot(solver_); }
  void step(const adapter::Motion& body, double lead, double dt) override {
    solver_.set_body_motion(body.displacement, body.velocity, lead);
    advance(dt);
    solver_.interface_pressure(pressure_);
    force_ = solver_.body_force();
  }
  std::span<const double> pressure() const override { return pressure_; }
  std::span<const double> total_force() const override { return force_; }
  void step_taken(double, double dt) override { step_output_(dt); }

  // One step of the fluid; a failure inside it leaves a state not worth keeping (stepping()).
  void advance(double dt) {
    stepping_ = true;
    solver_.step(dt);
    stepping_ = false;
    spent_ += solver_.times();
  }
  bool stepping() const { return stepping_; }
  const mps::StepTimes& spent() const { return spent_; }  // summed over all steps and tries

 private:
  mps::Solver& solver_;
  mps::Output& output_;
  std::function<void(double)> step_output_;
  std::vector<double> pressure_;
  std::array<double, mps::kDim> force_{};
  bool stepping_ = false;
  mps::StepTimes spent_;
};

int fluid_main(int argc, char** argv) {
  const CommandLine cl = parse_command_line(
      argc, argv, {"fluid_mps", "Moving Particle Semi-implicit fluid solver", {}});
  const config::Case cfg = load_case(cl.case_file);
  if (!cfg.has_fluid())
    throw UserError(cl.case_file + ": fluid section missing (required by fluid_mps)");
  if (!cfg.fluid().has_tank())
    throw UserError(cl.case_file + ": fluid.tank missing (required by fluid_mps)");
  if (cfg.fluid().threads() > 0) omp_set_num_threads(cfg.fluid().threads());
  refuse_what_cannot_fit(cfg, cl.case_file);
  mps::Solver solver(cfg, mps::build_scene(cfg, cl.case_file));
  mps::Output output(cfg, solver.scene(), cl.output_dir);
  const mps::Scene& scene = solver.scene();
  std::fprintf(
      stderr, "fluid_mps: %zu particles (%zu fluid, %zu body), n0 = %.4f, lambda/l0^2 = %.4f\n",
      solver.particles().size(), solver.particles().size() - solver.particles().first_fluid,
      solver.particles().body_count(), solver.model().n0_small,
      solver.model().lambda / (solver.model().l0 * solver.model().l0));

  // What every step ends with, coupled or not: the series, snapshots and the progress line.
  const int snapshot_every = cfg.fluid().snapshot_every(),
            series_every = cfg.fluid().series_every();
  Progress progress;
  double output_seconds = 0.0;
  auto step_output = [&](double dt) {
    const double output_start = wall_seconds();
    if (solver.steps() % series_every == 0) output.record(solver, dt);
    if (solver.steps() % snapshot_every == 0) output.snapshot(solver);
    output_seconds += wall_seconds() - output_start;
    progress.report(solver, dt, cfg.end_time());
  };
  std::optional<adapter::Participant> participant;
  if (cfg.has_structure()) {
    const config::Coupling& k = cfg.coupling();
    participant.emplace(
        adapter::Role::Fluid, "fluid_mps", coupling_address(cl, k),
        transport::Timing{k.heartbeat_interval(), k.participant_timeout(), k.connect_timeout()});
  }
  CoupledFluid coupled(solver, output, step_output);
  const double started = wall_seconds();
  try {
    if (participant) {
      const adapter::Start start =
          adapter::restart(coupled, adapter::Role::Fluid, cl.restart_dir, cl.restart_step);
      participant->initialize({mps::kDim,
                               scene.interface_reference,
                               scene.interface_normals,
                               scene.interface_areas,
                               {},
                               cfg.fluid().l0()});
      solver.set_turning_normals(participant->follows_deformation());
      solver.set_repeatable(participant->implicit());
      adapter::run(*participant, coupled, start, cl.output_dir);
    } else {
      if (!cl.restart_dir.empty())
        solver.load(CheckpointReader(checkpoint_path(cl.restart_dir, "fluid", cl.restart_step)));
      output.snapshot(solver);
      while (true) {
        const double left = cfg.end_time() - solver.time();
        if (left <= 1e-9 * cfg.end_time()) break;
        const double dt = fit_to_end(solver.stable_dt(), left);
        throw_if_interrupted();  // coupled, the coupler ends the run, at a step boundary
        coupled.advance(dt);
        step_output(dt);
      }
    }
    if (solver.steps() % snapshot_every != 0) output.snapshot(solver);
    const mps::StepTimes& spent = coupled.spent();
    std::fprintf(stderr,
                 "fluid_mps: profile: %.1f s wall over %lu steps: neighbours %.1f, surface %.1f, "
                 "PPE assembly %.1f, PPE set-up %.1f, PPE solve %.1f, reorder %.1f, rest of the "
                 "step %.1f, output %.1f, waiting for the coupler %.1f s\n",
                 wall_seconds() - started, solver.steps(), spent.neighbors, spent.surface,
                 spent.assembly, spent.setup, spent.solve, spent.reorder, spent.rest,
                 output_seconds, participant ? participant->waiting_seconds() : 0.0);
  } catch (const std::exception& e) {
    if (participant) participant->fail(e.what());
    if (coupled.stepping()) solver.restore_last_good();
    if (solver.steps() > 0) output.snapshot(solver);
    output.flush();
    throw;
  }
  if (solver.wall_returns() > 0)
    std::fprintf(
        stderr,
        "fluid_mps: %lu times a fluid particle crossed a tank wall or the body's face (spray "
        "between two wall particles) and was put back\n",
        solver.wall_returns());
  std::fprintf(stderr, "fluid_mps: finished at t = %g s after %lu steps\n", solver.time(),
               solver.steps());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return run_main("fluid_mps", fluid_main, argc, argv);
}
