#pragma once
// Conventional sequential staggered (CSS) coupling, one step:
//   1. both solvers propose their largest stable dt; the coupler decides (time_step.hpp);
//   2. the structure sends its interface state at t_n; it is mapped to the fluid's interface
//      particles (Eq. 27) and sent to the fluid;
//   3. the fluid advances to t_n+1 and returns interface pressures; they are mapped to the
//      structure's nodes (Eq. 26, or conservatively) and sent to the structure, which advances.
// Each arrow crosses a process boundary once per step and nothing flows back inside a step.
#include <memory>
#include <string>
#include <vector>

#include "case.pb.h"
#include "common/checkpoint.hpp"
#include "common/time_series.hpp"
#include "coupler/mapping/kfbi.hpp"
#include "coupler/transport/session.hpp"

namespace mpsfem::scheme {

class Css {
 public:
  // Builds the KFBI mapping from the participants' hellos.
  Css(const config::Case& cfg, transport::Session& session, const std::string& output_dir);
  // Runs to end_time from `step` at `time` (0, 0 unless restarted); writes its own restart file
  // into `checkpoint_dir` at every step the decision flags. Throws PeerFailure (or UserError).
  void run(unsigned long step = 0, double time = 0.0);
  // Writes the coupler's restart file for the steps completed so far; restore() takes back
  // the state it carries beyond step and time (the relaxed load).
  void write_checkpoint() const;
  void restore(const CheckpointReader& r);
  // One line for the log: wall time of run() so far and the mapping's share of it.
  std::string profile() const;

 private:
  void exchange_state();
  void exchange_load(double time, double dt, unsigned subcycles, double step_start_wall);

  const config::Case& cfg_;
  std::string output_dir_;
  unsigned long completed_ = 0;  // coupling steps completed
  double time_ = 0.0;
  transport::Session& session_;
  int dim_;
  std::unique_ptr<mapping::Kfbi> kfbi_;
  std::unique_ptr<TimeSeries> series_;
  wire::Envelope to_fluid_, to_structure_, decision_;
  std::vector<double> particle_force_;          // conservative transfer: -p n A per particle
  std::vector<double> structure_displacement_;  // of the structure's points, last state received
  std::vector<double> relaxed_;  // load passed on last: particle pressures, then the total force
  std::vector<double> row_;
  double start_wall_ = 0.0, mapping_seconds_ = 0.0;
  unsigned long first_step_ = 0;
};

}  // namespace mpsfem::scheme
