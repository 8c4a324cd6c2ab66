#include "coupler/scheme/coupling_scheme.hpp"

#include <cmath>
#include <cstdio>

#include "common/clock.hpp"
#include "common/interrupt.hpp"
#include "coupler/scheme/explicit_scheme.hpp"
#include "coupler/scheme/force_balance.hpp"
#include "coupler/scheme/implicit_scheme.hpp"
#include "coupler/scheme/time_step.hpp"

namespace mpsfem::scheme {

namespace {

void check_interface(const wire::Interface& iface, wire::Role role) {
  const std::size_t dim = iface.dimension();
  const std::size_t n = dim ? iface.positions_size() / dim : 0;
  const std::string who = transport::role_name(role);
  if (dim != 2)
    throw transport::PeerFailure(role, who + " interface has dimension " + std::to_string(dim) +
                                           "; this coupler maps 2D interfaces");
  if (n == 0 || static_cast<std::size_t>(iface.positions_size()) != n * dim ||
      static_cast<std::size_t>(iface.normals_size()) != n * dim ||
      static_cast<std::size_t>(iface.areas_size()) != n)
    throw transport::PeerFailure(
        role, who + " interface arrays disagree: " + std::to_string(iface.positions_size()) +
                  " position, " + std::to_string(iface.normals_size()) + " normal and " +
                  std::to_string(iface.areas_size()) + " area values");
}

}  // namespace

std::unique_ptr<CouplingScheme> make_scheme(const config::Case& cfg, transport::Session& session,
                                            const std::string& output_dir) {
  if (cfg.coupling().scheme() == config::Coupling::IMPLICIT)
    return std::make_unique<ImplicitScheme>(cfg, session, output_dir);
  return std::make_unique<ExplicitScheme>(cfg, session, output_dir);
}

CouplingScheme::CouplingScheme(const config::Case& cfg, transport::Session& session,
                               const std::string& output_dir)
    : cfg_(cfg), session_(session), output_dir_(output_dir) {
  const wire::Interface& fluid = session.hello(wire::FLUID).interface();
  const wire::Interface& structure = session.hello(wire::STRUCTURE).interface();
  check_interface(fluid, wire::FLUID);
  check_interface(structure, wire::STRUCTURE);
  mapping_ = mapping::make(
      cfg.coupling(), std::span(structure.positions().data(), structure.positions_size()),
      std::span(fluid.positions().data(), fluid.positions_size()), dim_, fluid.spacing());
  particle_force_.resize(fluid.positions_size());
  structure_displacement_.resize(structure.positions_size());
  no_displacement_.assign(structure.positions_size(), 0.0);
  load_.resize(fluid.areas_size() + dim_);
  series_ = std::make_unique<TimeSeries>(
      output_dir + "/coupler_series.csv", output_dir + "/coupler.h5",
      std::vector<std::string>{"t", "dt", "subcycles", "fx_fluid", "fy_fluid", "fx_structure",
                               "fy_structure", "mismatch", "iterations", "residual", "map_seconds",
                               "step_seconds"});
  row_.resize(series_->columns().size());
}

const wire::InterfaceState& CouplingScheme::receive_structure_state() {
  structure_in_ = session_.expect(wire::STRUCTURE, wire::Envelope::kState);
  const wire::InterfaceState& s = structure_in_.state();
  const int n_nodes = mapping_->nodes();
  if (s.displacement_size() != n_nodes * dim_ || s.velocity_size() != n_nodes * dim_)
    throw transport::PeerFailure(
        wire::STRUCTURE, "structure sent a state of " + std::to_string(s.displacement_size()) +
                             " values for " + std::to_string(n_nodes) + " nodes in 2D");
  return s;
}

void CouplingScheme::send_fluid_state(unsigned long step, double time, unsigned iteration,
                                      std::span<const double> displacement,
                                      std::span<const double> velocity) {
  const int n_particles = mapping_->particles();
  wire::InterfaceState& out = *to_fluid_.mutable_state();
  out.set_step(step);
  out.set_time(time);
  out.set_iteration(iteration);
  out.mutable_displacement()->Resize(n_particles * dim_, 0.0);
  out.mutable_velocity()->Resize(n_particles * dim_, 0.0);
  std::copy(displacement.begin(), displacement.end(), structure_displacement_.begin());
  const double map_start = wall_seconds();
  mapping_->nodes_to_particles(
      displacement, dim_,
      std::span(out.mutable_displacement()->mutable_data(), n_particles * dim_));
  mapping_->nodes_to_particles(
      velocity, dim_, std::span(out.mutable_velocity()->mutable_data(), n_particles * dim_));
  mapping_seconds_ += wall_seconds() - map_start;
  session_.send(wire::FLUID, to_fluid_);
}

CouplingScheme::Forces CouplingScheme::pass_load(unsigned long step, double time,
                                                 unsigned iteration) {
  const wire::Envelope in = session_.expect(wire::FLUID, wire::Envelope::kLoad);
  const wire::InterfaceLoad& l = in.load();
  const int n_nodes = mapping_->nodes(), n_particles = mapping_->particles();
  if (l.pressure_size() != n_particles)
    throw transport::PeerFailure(wire::FLUID, "fluid sent " + std::to_string(l.pressure_size()) +
                                                  " pressures for " + std::to_string(n_particles) +
                                                  " interface particles");
  const double map_start = wall_seconds();
  const wire::Interface& fluid = session_.hello(wire::FLUID).interface();
  const wire::Interface& structure = session_.hello(wire::STRUCTURE).interface();
  std::copy(l.pressure().begin(), l.pressure().end(), load_.begin());
  double* total = load_.data() + n_particles;
  if (l.total_force_size() == dim_)
    std::copy(l.total_force().begin(), l.total_force().end(), total);
  else
    pressure_force(fluid, l.pressure().data(), dim_, total);
  shape_load(load_);
  Forces f;
  std::copy(total, total + dim_, f.fluid);
  const double* pressure = load_.data();
  wire::InterfaceLoad& out = *to_structure_.mutable_load();
  out.set_step(step);
  out.set_time(time);
  out.set_iteration(iteration);
  out.mutable_total_force()->Assign(total, total + dim_);
  if (cfg_.coupling().force_transfer() == config::Coupling::CONSERVATIVE) {
    for (int j = 0; j < n_particles; ++j)
      for (int d = 0; d < dim_; ++d)
        particle_force_[j * dim_ + d] = -pressure[j] * fluid.normals(j * dim_ + d) * fluid.areas(j);
    out.clear_pressure();
    out.mutable_nodal_force()->Resize(n_nodes * dim_, 0.0);
    mapping_->lump_forces_to_nodes(
        particle_force_, dim_,
        std::span(out.mutable_nodal_force()->mutable_data(), n_nodes * dim_));
    for (int i = 0; i < n_nodes; ++i)
      for (int d = 0; d < dim_; ++d) f.structure[d] += out.nodal_force(i * dim_ + d);
  } else {
    out.clear_nodal_force();
    out.mutable_pressure()->Resize(n_nodes, 0.0);
    mapping_->particles_to_nodes(std::span(pressure, n_particles), 1,
                                 std::span(out.mutable_pressure()->mutable_data(), n_nodes));
    // The resultant as the structure integrates its load: along its segments, where it takes
    // them (a pointwise sum with lumped areas misplaces a plate's corners: 20% of the end cap's
    // force on the flap of cases/tank_flap_coarse.case), or point by point.
    if (structure.loads_on_segments() && structure.connectivity_size() > 0)
      segment_force(structure,
                    structure.follows_deformation() ? structure_displacement_ : no_displacement_,
                    out.pressure().data(), dim_, f.structure);
    else
      pressure_force(structure, out.pressure().data(), dim_, f.structure);
  }
  mapping_seconds_ += wall_seconds() - map_start;
  session_.send(wire::STRUCTURE, to_structure_);
  return f;
}

void CouplingScheme::write_checkpoint() const {
  CheckpointWriter w(checkpoint_path(output_dir_, "coupler", completed_));
  w.stamp("case", cfg_.name());  // a restart names the case a set of files belongs to
  w.put("step", static_cast<double>(completed_));
  w.put("time", time_);
  save_state(w);
  w.commit();
}

std::string CouplingScheme::profile() const {
  const double wall = wall_seconds() - start_wall_;
  const unsigned long steps = completed_ - first_step_;
  char line[256];
  std::snprintf(line, sizeof line,
                "%.1f s wall over %lu coupling steps; mapping (KFBI, both ways) %.3f s (%.1f us a "
                "step), the rest waiting for the solvers and passing messages",
                wall, steps, mapping_seconds_, steps ? 1e6 * mapping_seconds_ / steps : 0.0);
  return line;
}

void CouplingScheme::run(unsigned long first_step, double time) {
  start_wall_ = wall_seconds();
  first_step_ = first_step;
  completed_ = first_step;
  time_ = time;
  const double end_time = cfg_.end_time();
  for (wire::Role role : {wire::FLUID, wire::STRUCTURE}) {
    wire::Envelope welcome;
    welcome.mutable_welcome()->set_end_time(end_time);
    const wire::Role other = role == wire::FLUID ? wire::STRUCTURE : wire::FLUID;
    welcome.mutable_welcome()->set_interface_points(session_.hello(other).interface().areas_size());
    welcome.mutable_welcome()->set_follows_deformation(
        session_.hello(wire::STRUCTURE).interface().follows_deformation());
    welcome.mutable_welcome()->set_implicit(implicit());
    session_.send(role, welcome);
  }
  const int every = cfg_.coupling().checkpoint_every();
  for (unsigned long step = first_step;; ++step) {
    const double step_start = wall_seconds();
    const double map_before = mapping_seconds_;
    const wire::Envelope pf = session_.expect(wire::FLUID, wire::Envelope::kDtProposal);
    const wire::Envelope ps = session_.expect(wire::STRUCTURE, wire::Envelope::kDtProposal);
    for (const auto* p : {&pf, &ps})
      if (p->dt_proposal().step() != step || !(p->dt_proposal().dt_max() > 0.0)) {
        const wire::Role who = p == &pf ? wire::FLUID : wire::STRUCTURE;
        throw transport::PeerFailure(
            who, std::string(transport::role_name(who)) +
                     " proposed dt_max = " + std::to_string(p->dt_proposal().dt_max()) +
                     " at step " + std::to_string(p->dt_proposal().step()) + " (coupler at step " +
                     std::to_string(step) + ")");
      }
    const double time_left = end_time - time;
    wire::DtDecision& d = *decision_.mutable_dt_decision();
    d.set_step(step);
    d.set_time(time);
    // Stop when what is left is round-off of the last step.
    // A signal ends the run at this step boundary, where all three can write restart files.
    const bool signalled = interrupted();
    d.set_stop(time_left <= 1e-9 * end_time || signalled);
    const StepDecision sd =
        decide_step(pf.dt_proposal().dt_max(), ps.dt_proposal().dt_max(), cfg_.coupling().max_dt(),
                    time_left, cfg_.coupling().time_step_rule());
    d.set_dt(sd.dt);
    d.set_subcycles(sd.subcycles);
    d.set_checkpoint(every > 0 && (signalled || (step + 1) % every == 0));
    session_.send(wire::FLUID, decision_);
    session_.send(wire::STRUCTURE, decision_);
    if (signalled) {
      if (d.checkpoint()) write_checkpoint();
      series_->flush();
      throw UserError("interrupted at step " + std::to_string(step) + ", t = " +
                      std::to_string(time) + (d.checkpoint() ? " (restart files written)" : ""));
    }
    if (d.stop()) break;
    const Outcome o = couple(step, time, sd.dt);
    time += sd.dt;
    completed_ = step + 1;
    time_ = time;
    if (d.checkpoint()) write_checkpoint();

    const double norm = std::hypot(o.forces.fluid[0], o.forces.fluid[1]);
    const double gap = std::hypot(o.forces.fluid[0] - o.forces.structure[0],
                                  o.forces.fluid[1] - o.forces.structure[1]);
    row_ = {time,
            sd.dt,
            static_cast<double>(sd.subcycles),
            o.forces.fluid[0],
            o.forces.fluid[1],
            o.forces.structure[0],
            o.forces.structure[1],
            norm > 0.0 ? gap / norm : gap,
            static_cast<double>(o.iterations),
            o.residual,
            mapping_seconds_ - map_before,
            wall_seconds() - step_start};
    series_->append(row_);
  }
  series_->flush();
}

}  // namespace mpsfem::scheme
