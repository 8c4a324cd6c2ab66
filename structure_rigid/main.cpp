// structure_rigid: the rigid-body structure participant, an alternative to structure_fem that
// speaks the same protocol. Writes OUTPUT/structure_series.csv (and structure.h5), and the load
// it received along its surface at the fluid's snapshot steps (structure_surface.h5 and .xdmf).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/case_loader.hpp"
#include "common/checkpoint.hpp"
#include "common/cli.hpp"
#include "common/clock.hpp"
#include "common/error.hpp"
#include "common/snapshots.hpp"
#include "common/time_series.hpp"
#include "common/water_entry.hpp"
#include "coupler/adapter/driver.hpp"
#include "structure_rigid/rigid_body.hpp"

namespace {

using namespace mpsfem;

// In a moving tank the results are in its frame, and the tank's pose (m, rad) closes the row.
void record(TimeSeries& series, double t, const rigid::RigidBody& body, const Eigen::Vector3d& f,
            const WaterEntry& m, const TankMotion& tank) {
  const TankMotion::Pose pose = tank.pose(t);
  const double row[] = {t,
                        body.q().x(),
                        body.q().y(),
                        body.q().z(),
                        body.v().x(),
                        body.v().y(),
                        body.v().z(),
                        f.x(),
                        f.y(),
                        m.penetration(body.q().y() - m.keel_below_centre),
                        m.coefficient(f.y()),
                        pose.x,
                        pose.y,
                        pose.angle};
  series.append(std::span(row, tank.moving() ? std::size(row) : std::size(row) - 3));
}

// The load the body received along its surface, as the fluid's surface.h5 has the fluid's: the
// interface nodes as a closed polyline where they are, the arc length s at each node's middle and
// the pressure p it received (for a conservative transfer, its force's normal part over its
// wetted length).
class SurfaceLoad {
 public:
  SurfaceLoad(const rigid::RigidBody& body, const std::string& dir)
      : body_(body), snapshots_(dir + "/structure_surface.h5", "Polyline", 2) {
    const auto n = static_cast<std::size_t>(body.nodes());
    std::vector<int> segments;
    for (std::size_t k = 0; k < n; ++k) {
      segments.insert(segments.end(), {static_cast<int>(k), static_cast<int>((k + 1) % n)});
      arc_.push_back((k == 0 ? 0.0 : arc_.back() + 0.5 * body.areas()[k - 1]) +
                     0.5 * body.areas()[k]);
    }
    snapshots_.set_connectivity(segments);
    x_.resize(n);
    y_.resize(n);
    p_.assign(n, 0.0);
    displacement_.resize(2 * n);
    velocity_.resize(2 * n);
  }
  void received(const adapter::Load& load) {
    const bool pressure = load.kind == adapter::LoadKind::Pressure;
    const double c = std::cos(body_.q().z()), s = std::sin(body_.q().z());
    for (std::size_t k = 0; k < p_.size(); ++k) {
      const double nx = body_.reference_normals()[2 * k], ny = body_.reference_normals()[2 * k + 1];
      p_[k] = pressure ? load.values[k]
                       : -(load.values[2 * k] * (c * nx - s * ny) +
                           load.values[2 * k + 1] * (s * nx + c * ny)) /
                             body_.areas()[k];
    }
  }
  void write(double t) {
    body_.interface_state(displacement_, velocity_);
    for (std::size_t k = 0; k < p_.size(); ++k) {
      x_[k] = body_.reference_positions()[2 * k] + displacement_[2 * k];
      y_[k] = body_.reference_positions()[2 * k + 1] + displacement_[2 * k + 1];
    }
    snapshots_.begin(t, p_.size());
    snapshots_.write("x", x_);
    snapshots_.write("y", y_);
    snapshots_.write("s", arc_);
    snapshots_.write("p", p_);
    snapshots_.end();
  }

 private:
  const rigid::RigidBody& body_;
  Snapshots snapshots_;
  std::vector<double> arc_, x_, y_, p_, displacement_, velocity_;
};

// The rigid body as the coupler's structure participant (coupler/adapter/driver.hpp).
class CoupledBody final : public adapter::StructureSolver {
 public:
  CoupledBody(rigid::RigidBody& body, TimeSeries& series, const WaterEntry& measures,
              const TankMotion& tank, unsigned long series_every, SurfaceLoad& surface,
              unsigned long snapshot_every)
      : body_(body),
        series_(series),
        measures_(measures),
        tank_(tank),
        series_every_(series_every),
        surface_(surface),
        snapshot_every_(snapshot_every),
        displacement_(2 * body.nodes()),
        velocity_(2 * body.nodes()) {}

  // Newmark is unconditionally stable for a rigid body: no limit of its own.
  double stable_dt() const override { return std::numeric_limits<double>::infinity(); }
  void keep_step_start() override { start_ = body_.state(); }
  void return_to_step_start() override { body_.restore(start_); }
  void save(CheckpointWriter& w) const override { body_.save(w); }
  void load(const CheckpointReader& r) override { body_.load(r); }
  adapter::Motion motion() override {
    body_.interface_state(displacement_, velocity_);
    return {displacement_, velocity_};
  }
  void step(const adapter::Load& l, double time, double dt, unsigned subcycles) override {
    load_ = body_.resultant(l);
    surface_.received(l);
    const double h = dt / subcycles;
    for (unsigned s = 0; s < subcycles; ++s) body_.step(h, load_, time + (s + 1) * h);
  }
  void step_taken(double time, double) override {
    if (++taken_ % series_every_ == 0) record(series_, time, body_, load_, measures_, tank_);
    if (taken_ % snapshot_every_ == 0) surface_.write(time);
  }

 private:
  rigid::RigidBody& body_;
  TimeSeries& series_;
  const WaterEntry& measures_;
  const TankMotion& tank_;
  const unsigned long series_every_;
  SurfaceLoad& surface_;
  const unsigned long snapshot_every_;
  std::vector<double> displacement_, velocity_;
  Eigen::Vector3d load_ = Eigen::Vector3d::Zero();
  rigid::RigidBody::State start_{};
  unsigned long taken_ = 0;
};

int rigid_main(int argc, char** argv) {
  const CommandLine cl =
      parse_command_line(argc, argv, {"structure_rigid", "rigid-body structure participant", {}});
  const config::Case cfg = load_case(cl.case_file);
  if (!cfg.has_structure() || !cfg.structure().has_rigid())
    throw UserError(cl.case_file + ": structure.rigid missing (required by structure_rigid)");
  rigid::RigidBody body(cfg);
  const config::Coupling& k = cfg.coupling();
  adapter::Participant participant(
      adapter::Role::Structure, "structure_rigid", coupling_address(cl, k),
      {k.heartbeat_interval(), k.participant_timeout(), k.connect_timeout()});
  try {  // a failure in setting up is this solver's failure too: the coupler is told
    const TankMotion tank(cfg);
    std::vector<std::string> columns = {"t",     "x",  "y",  "theta",       "vx", "vy",
                                        "omega", "fx", "fy", "penetration", "cd"};
    if (tank.moving()) columns.insert(columns.end(), {"tank_x", "tank_y", "tank_angle"});
    TimeSeries series(cl.output_dir + "/structure_series.csv", cl.output_dir + "/structure.h5",
                      columns);
    const WaterEntry measures(cfg);
    // A resumed run's series continues the first run's: its row at the restart time is there.
    if (cl.restart_dir.empty()) record(series, 0.0, body, Eigen::Vector3d::Zero(), measures, tank);
    // The surface's load at the fluid's snapshot steps (a coupling step is a fluid step).
    SurfaceLoad surface(body, cl.output_dir);
    if (cl.restart_dir.empty()) surface.write(0.0);
    CoupledBody coupled(body, series, measures, tank, cfg.structure().series_every(), surface,
                        cfg.fluid().snapshot_every());
    const adapter::Start start =
        adapter::restart(coupled, adapter::Role::Structure, cl.restart_dir, cl.restart_step);
    participant.initialize({2, body.reference_positions(), body.reference_normals(), body.areas(),
                            body.segments(), body.areas().front()});
    const double started = wall_seconds();
    const unsigned long steps = adapter::run(participant, coupled, start, cl.output_dir);
    const double wall = wall_seconds() - started, waiting = participant.waiting_seconds();
    std::fprintf(stderr,
                 "structure_rigid: profile: %.1f s wall over %lu steps: own work %.2f s, waiting "
                 "for the coupler %.1f s\n",
                 wall, steps, wall - waiting, waiting);
  } catch (const std::exception& e) {
    participant.fail(e.what());
    throw;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return mpsfem::run_main("structure_rigid", rigid_main, argc, argv);
}
