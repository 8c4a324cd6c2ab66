#pragma once
// One participant's coupled run, the same for every solver (docs/protocol.md): from the restart
// files if any, the step loop with the time-step negotiation, the implicit scheme's repeats with
// their rollbacks, the restart files the coupler asks for, and the end of the run. A solver
// implements the side of its role; the driver does the rest.
#include <span>
#include <string>

#include "common/checkpoint.hpp"
#include "coupler/adapter/participant.hpp"

namespace mpsfem::adapter {

// What every coupled solver gives the driver.
class CoupledSolver {
 public:
  virtual ~CoupledSolver() = default;
  // Its largest stable step now (+inf for none).
  virtual double stable_dt() const = 0;
  // The state at the start of the step, for the implicit scheme to return to bit for bit.
  virtual void keep_step_start() = 0;
  virtual void return_to_step_start() = 0;
  // Its restart file (the driver adds the coupling step and time), and its reading.
  virtual void save(CheckpointWriter& w) const = 0;
  virtual void load(const CheckpointReader& r) = 0;
  // Before the first step (after the restart file, if any): output of the start.
  virtual void begin() {}
  // After each step the coupler took, at the step's end time: output.
  virtual void step_taken(double /*time*/, double /*dt*/) {}
};

// The fluid: a step answers the body's motion with the load on it. `body` is the interface's
// state `lead` after the step's start: 0 in the explicit scheme (the state at t_n), dt in the
// implicit one (its iterate of the state at t_n+1); the body moves at its velocity through it
// (docs/protocol.md).
class FluidSolver : public CoupledSolver {
 public:
  virtual void step(const Motion& body, double lead, double dt) = 0;
  virtual std::span<const double> pressure() const = 0;     // per interface point
  virtual std::span<const double> total_force() const = 0;  // its own integral, or empty
};

// The structure: a step answers a load with the motion of its interface.
class StructureSolver : public CoupledSolver {
 public:
  // Displacement and velocity of the interface points now (valid until the next call).
  virtual Motion motion() = 0;
  // From `time`, the step's start, to time + dt in `subcycles` steps of its own.
  virtual void step(const Load& load, double time, double dt, unsigned subcycles) = 0;
};

// Where a run starts: a fresh one at step 0, t = 0, or where restart() put it.
struct Start {
  unsigned long step = 0;
  double time = 0.0;
};

// Loads the solver's state from DIR/checkpoint_<fluid|structure>_<step>.h5, or, with no DIR,
// starts afresh. Called before Participant::initialize(), so that a damaged file stops the
// solver before the run begins.
Start restart(CoupledSolver& solver, Role role, const std::string& dir, long step);

// Runs from the welcome (initialize() done) to the coupler's stop and finalizes; restart files
// go to DIR/checkpoint_<fluid|structure>_<step>.h5. Returns the coupling steps taken. On any
// failure the coupler is told (Participant::fail) and the exception goes on.
unsigned long run(Participant& p, FluidSolver& solver, const Start& start, const std::string& dir);
unsigned long run(Participant& p, StructureSolver& solver, const Start& start,
                  const std::string& dir);

}  // namespace mpsfem::adapter
