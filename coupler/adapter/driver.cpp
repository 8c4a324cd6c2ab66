#include "coupler/adapter/driver.hpp"

namespace mpsfem::adapter {

namespace {

// The loop both roles share; one_try(d) runs one try of the step, up to the coupler's verdict.
const char* file_of(Role role) {
  return role == Role::Fluid ? "fluid" : "structure";
}

template <class OneTry>
unsigned long drive(Participant& p, CoupledSolver& solver, const Start& start,
                    const std::string& dir, const char* who, OneTry&& one_try) {
  try {
    p.resume(start.step, start.time);
    solver.begin();
    auto save = [&] {
      write_checkpoint(dir, who, p.step(), [&](CheckpointWriter& w) {
        w.put("coupling_step", static_cast<double>(p.step()));
        w.put("coupling_time", p.time());  // first: a failed write names the time
        solver.save(w);
      });
    };
    unsigned long taken = 0;
    while (true) {
      const Decision d = p.negotiate(solver.stable_dt());
      if (d.stop) {
        if (d.checkpoint) save();  // the coupler ends the run here (a signal): a last one
        break;
      }
      if (p.implicit()) solver.keep_step_start();
      // The implicit scheme repeats the step from its start until the interface converges.
      for (one_try(d); !p.converged(); one_try(d)) solver.return_to_step_start();
      p.advance(d.dt);
      ++taken;
      if (d.checkpoint) save();
      solver.step_taken(p.time(), d.dt);
    }
    p.finalize();
    return taken;
  } catch (const std::exception& e) {
    p.fail(e.what());
    throw;
  }
}

}  // namespace

Start restart(CoupledSolver& solver, Role role, const std::string& dir, long step) {
  if (dir.empty()) return {};
  const CheckpointReader r(checkpoint_path(dir, file_of(role), static_cast<unsigned long>(step)));
  solver.load(r);
  return {r.count("coupling_step"), r.scalar("coupling_time")};
}

unsigned long run(Participant& p, FluidSolver& solver, const Start& start, const std::string& dir) {
  return drive(p, solver, start, dir, file_of(Role::Fluid), [&](const Decision& d) {
    solver.step(p.read_state(), p.implicit() ? d.dt : 0.0, d.dt);
    p.write_load(solver.pressure(), solver.total_force());
  });
}

unsigned long run(Participant& p, StructureSolver& solver, const Start& start,
                  const std::string& dir) {
  // The structure's state at the start of the step goes out with the first try; in the implicit
  // scheme its state at the end of each try too.
  return drive(p, solver, start, dir, file_of(Role::Structure), [&](const Decision& d) {
    if (p.iteration() == 0) {
      const Motion m = solver.motion();
      p.write_state(m.displacement, m.velocity);
    }
    solver.step(p.read_load(), p.time(), d.dt, d.subcycles);
    if (p.implicit()) {
      const Motion m = solver.motion();
      p.write_state(m.displacement, m.velocity);
    }
  });
}

}  // namespace mpsfem::adapter
