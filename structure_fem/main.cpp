// structure_fem: the finite element structure solver. Standalone it runs a static, modal
// (--modes K) or transient analysis with the case's prescribed loads; with a fluid in the case it
// is the structure participant of the coupler.
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <span>

#include "common/case_loader.hpp"
#include "common/checkpoint.hpp"
#include "common/cli.hpp"
#include "common/clock.hpp"
#include "common/error.hpp"
#include "common/step_size.hpp"
#include "common/time_series.hpp"
#include "common/water_entry.hpp"
#include "coupler/adapter/driver.hpp"
#include "structure_fem/frame_load.hpp"
#include "structure_fem/mesh_snapshots.hpp"
#include "structure_fem/modal.hpp"
#include "structure_fem/newmark.hpp"

namespace {

using namespace mpsfem;
using Eigen::VectorXd;

// The common velocity of a strip's or a Gmsh mesh's supports (zero for other structures): the
// structure is solved in their frame, an inertial one, and moves with them besides its
// deformation.
std::array<double, 2> support_velocity(const config::Case& cfg) {
  const auto& f = cfg.structure().fem();
  const auto& supports = f.has_strip() ? f.strip().supports() : f.gmsh().supports();
  if (supports.empty()) return {0.0, 0.0};
  const config::Vector& v = supports[0].velocity();
  return {v.x(), v.y()};
}

// structure_series.csv: centroid and load always; ring diameters, beam tip or a strip's probes
// as the mesh allows.
class Recorder {
 public:
  Recorder(const config::Case& cfg, const fem::Model& model, const std::string& dir)
      : model_(model),
        mesh_(model.mesh()),
        entry_(cfg),
        tank_(cfg),
        support_velocity_(support_velocity(cfg)) {
    surface_.resize(2 * mesh_.interface.size());
    surface_velocity_.resize(surface_.size());
    std::vector<std::string> cols = {"t", "x", "y", "vx", "vy", "fx", "fy"};
    ring_ = mesh_.diameter_nodes[0] >= 0;
    if (ring_) cols.insert(cols.end(), {"d_vertical", "d_horizontal", "max_radial_dev"});
    if (ring_ && entry_.active()) cols.insert(cols.end(), {"penetration", "cd"});
    if (!mesh_.tip_nodes.empty()) cols.insert(cols.end(), {"tip_dx", "tip_dy"});
    const auto& fem = cfg.structure().fem();
    for (const config::DisplacementProbe& p :
         fem.has_strip() ? fem.strip().probes() : fem.gmsh().probes())
      cols.insert(cols.end(), {"dx_" + p.name(), "dy_" + p.name(), "dn_" + p.name()});
    // In a moving tank the results are in its frame; where the tank is (m, rad).
    if (tank_.moving()) cols.insert(cols.end(), {"tank_x", "tank_y", "tank_angle"});
    series_ = std::make_unique<TimeSeries>(dir + "/structure_series.csv",
                                           dir + "/structure_series.h5", cols);
    row_.resize(cols.size());
    // Lumped nodal masses (row sums of M) weight the centroid.
    const VectorXd ones = VectorXd::Ones(mesh_.dofs());
    const VectorXd rows = model.mass() * ones;
    for (int n = 0; n < mesh_.nodes(); ++n) weight_.push_back(rows[n * mesh_.dofs_per_node]);
    total_ = 0.0;
    for (double w : weight_) total_ += w;
  }

  void record(double t, const VectorXd& u, const VectorXd& v, double fx, double fy) {
    const int dpn = mesh_.dofs_per_node;
    double c[4] = {};
    for (int n = 0; n < mesh_.nodes(); ++n) {
      c[0] += weight_[n] * (mesh_.x[n] + u[n * dpn]);
      c[1] += weight_[n] * (mesh_.y[n] + u[n * dpn + 1]);
      c[2] += weight_[n] * v[n * dpn];
      c[3] += weight_[n] * v[n * dpn + 1];
    }
    std::size_t k = 0;
    row_[k++] = t;
    // The centroid where it is: with the supports' motion (u is relative to it).
    const double moved[4] = {support_velocity_[0] * t, support_velocity_[1] * t,
                             support_velocity_[0], support_velocity_[1]};
    for (int q = 0; q < 4; ++q) row_[k++] = c[q] / total_ + moved[q];
    row_[k++] = fx;
    row_[k++] = fy;
    auto pos = [&](int n, int d) { return (d == 0 ? mesh_.x[n] : mesh_.y[n]) + u[n * dpn + d]; };
    if (ring_) {
      const auto& q = mesh_.diameter_nodes;  // 0, 90, 180, 270 degrees
      row_[k++] = (pos(q[1], 1) - pos(q[3], 1)) - (mesh_.y[q[1]] - mesh_.y[q[3]]);
      row_[k++] = (pos(q[0], 0) - pos(q[2], 0)) - (mesh_.x[q[0]] - mesh_.x[q[2]]);
      const double cx = c[0] / total_, cy = c[1] / total_;
      double cx0 = 0.0, cy0 = 0.0;
      for (int n = 0; n < mesh_.nodes(); ++n) {
        cx0 += weight_[n] * mesh_.x[n] / total_;
        cy0 += weight_[n] * mesh_.y[n] / total_;
      }
      double dev = 0.0, lowest = 1e300;
      for (int n : mesh_.interface) {
        const double r = std::hypot(pos(n, 0) - cx, pos(n, 1) - cy);
        const double r0 = std::hypot(mesh_.x[n] - cx0, mesh_.y[n] - cy0);
        dev = std::max(dev, std::fabs(r - r0));
      }
      // The lowest point of the wetted face (a frame's lies t/2 outside its node).
      model_.interface_motion(u, v, surface_, surface_velocity_);
      for (std::size_t p = 0; p < mesh_.interface.size(); ++p)
        lowest = std::min(lowest, mesh_.y[mesh_.interface[p]] + mesh_.interface_offsets[2 * p + 1] +
                                      surface_[2 * p + 1]);
      row_[k++] = dev;
      if (entry_.active()) {
        row_[k++] = entry_.penetration(lowest);
        row_[k++] = entry_.coefficient(fy);
      }
    }
    if (!mesh_.tip_nodes.empty()) {
      double dx = 0.0, dy = 0.0;
      for (int n : mesh_.tip_nodes) {
        dx += u[n * dpn] / mesh_.tip_nodes.size();
        dy += u[n * dpn + 1] / mesh_.tip_nodes.size();
      }
      row_[k++] = dx;
      row_[k++] = dy;
    }
    for (std::size_t q = 0; q < mesh_.probe_nodes.size(); ++q) {
      const int n = mesh_.probe_nodes[q];
      row_[k++] = u[n * dpn];
      row_[k++] = u[n * dpn + 1];
      row_[k++] =
          u[n * dpn] * mesh_.probe_normals[2 * q] + u[n * dpn + 1] * mesh_.probe_normals[2 * q + 1];
    }
    if (tank_.moving()) {
      const TankMotion::Pose pose = tank_.pose(t);
      row_[k++] = pose.x;
      row_[k++] = pose.y;
      row_[k++] = pose.angle;
    }
    series_->append(row_);
  }

 private:
  const fem::Model& model_;
  const fem::Mesh& mesh_;
  WaterEntry entry_;
  const TankMotion tank_;
  const std::array<double, 2> support_velocity_;
  bool ring_ = false;
  std::unique_ptr<TimeSeries> series_;
  std::vector<double> row_, weight_, surface_, surface_velocity_;
  double total_ = 0.0;
};

// The interface's characteristic point spacing: its mean wetted length per point.
double mean_spacing(const fem::Mesh& mesh) {
  double sum = 0.0;
  for (double a : mesh.interface_areas) sum += a;
  return sum / mesh.interface_areas.size();
}

// The resultant (x, y) of nodal forces.
std::array<double, 2> resultant(const fem::Mesh& mesh, const VectorXd& f) {
  std::array<double, 2> sum{};
  for (int n = 0; n < mesh.nodes(); ++n)
    for (int d = 0; d < 2; ++d) sum[d] += f[n * mesh.dofs_per_node + d];
  return sum;
}

VectorXd tip_load(const config::Case& cfg, const fem::Model& model) {
  VectorXd f = VectorXd::Zero(model.mesh().dofs());
  const auto& mesh = model.mesh();
  if (!cfg.structure().fem().has_beam()) return f;
  const auto& p = cfg.structure().fem().beam().tip_load();
  for (int n : mesh.tip_nodes) {
    f[n * mesh.dofs_per_node] += p.x() / mesh.tip_nodes.size();
    f[n * mesh.dofs_per_node + 1] += p.y() / mesh.tip_nodes.size();
  }
  return f;
}

int run_modes(const fem::Model& model, int count, const std::string& dir) {
  const fem::Modes modes = fem::natural_modes(model, count);
  TimeSeries csv(dir + "/modes.csv", "", {"mode", "frequency_hz", "rigid_body"});
  fem::MeshSnapshots shapes(model, dir);
  for (std::size_t q = 0; q < modes.frequencies.size(); ++q) {
    std::printf("%.6g\n", modes.frequencies[q]);
    const double row[] = {static_cast<double>(q + 1), modes.frequencies[q],
                          modes.frequencies[q] == 0.0 ? 1.0 : 0.0};
    csv.append(row);
    // Each mode as a snapshot whose "time" is its index, scaled to a peak displacement of 1 cm.
    const VectorXd shape = modes.shapes.col(q);
    const double peak = shape.cwiseAbs().maxCoeff();
    shapes.write(static_cast<double>(q + 1), peak > 0 ? VectorXd(shape * (0.01 / peak)) : shape,
                 VectorXd::Zero(shape.size()));
  }
  std::fprintf(stderr, "structure_fem: %d rigid-body modes among the %zu lowest\n",
               modes.rigid_body_modes, modes.frequencies.size());
  return 0;
}

// structure_fem as the coupler's structure participant (coupler/adapter/driver.hpp).
class CoupledStructure final : public adapter::StructureSolver {
 public:
  CoupledStructure(const config::Case& cfg, const fem::Model& model, fem::Newmark& newmark,
                   fem::FrameLoad& frame, Recorder& recorder, fem::MeshSnapshots& snapshots)
      : model_(model),
        newmark_(newmark),
        frame_(frame),
        recorder_(recorder),
        snapshots_(snapshots),
        snapshot_every_(cfg.structure().fem().snapshot_every()),
        series_every_(cfg.structure().series_every()),
        displacement_(2 * model.mesh().interface.size()),
        velocity_(displacement_.size()),
        fluid_(Eigen::VectorXd::Zero(model.mesh().dofs())),
        support_velocity_(support_velocity(cfg)) {
    pressure_.reserve(model.mesh().interface.size());
  }

  double stable_dt() const override { return model_.stable_dt(); }
  void keep_step_start() override {
    newmark_.keep(start_);
    start_time_ = time_;
  }
  void return_to_step_start() override {
    newmark_.restore(start_);
    time_ = start_time_;
  }
  void save(CheckpointWriter& w) const override {
    newmark_.save(w);
    w.put("time", time_);
  }
  void load(const CheckpointReader& r) override {
    newmark_.load(r);
    time_ = r.scalar("time");
  }
  // The interface's motion: the deformation and, for a strip, its supports' motion.
  adapter::Motion motion() override {
    model_.interface_motion(newmark_.displacement(), newmark_.velocity(), displacement_, velocity_);
    for (std::size_t p = 0; p < displacement_.size() / 2; ++p)
      for (int d = 0; d < 2; ++d) {
        displacement_[2 * p + d] += support_velocity_[d] * time_;
        velocity_[2 * p + d] += support_velocity_[d];
      }
    return {displacement_, velocity_};
  }
  void step(const adapter::Load& l, double time, double dt, unsigned subcycles) override {
    const double solve_start = wall_seconds();
    const VectorXd& u = newmark_.displacement();  // the load acts on the step's start
    fluid_.setZero();
    if (l.kind == adapter::LoadKind::Pressure) {
      model_.add_pressure_load(l.values, u, fluid_);
      pressure_.assign(l.values.begin(), l.values.end());  // for the snapshots
    } else {
      model_.add_point_forces(l.values, u, fluid_);
      pressure_.clear();
    }
    const double h = dt / subcycles;
    for (unsigned s = 0; s < subcycles; ++s) {  // Newmark's load is the one at the step's end
      load_.noalias() =
          frame_.at(time + (s + 1) * h, newmark_.displacement(), newmark_.velocity()) + fluid_;
      newmark_.step(h, load_);
    }
    solve_seconds_ += wall_seconds() - solve_start;
    substeps_ += subcycles;
    time_ = time + dt;
  }
  void step_taken(double time, double) override {
    const double output_start = wall_seconds();
    ++taken_;
    const auto [fx, fy] = resultant(model_.mesh(), fluid_);
    if (taken_ % series_every_ == 0)
      recorder_.record(time, newmark_.displacement(), newmark_.velocity(), fx, fy);
    if (taken_ % snapshot_every_ == 0) {
      // The mesh where it is: its supports' motion added to the deformation.
      const fem::Mesh& mesh = model_.mesh();
      moved_ = newmark_.displacement();
      moved_velocity_ = newmark_.velocity();
      for (int n = 0; n < mesh.nodes(); ++n)
        for (int d = 0; d < 2; ++d) {
          moved_[n * mesh.dofs_per_node + d] += support_velocity_[d] * time;
          moved_velocity_[n * mesh.dofs_per_node + d] += support_velocity_[d];
        }
      snapshots_.write(time, moved_, moved_velocity_,
                       fem::MeshSnapshots::FluidLoad{fluid_, pressure_});
    }
    output_seconds_ += wall_seconds() - output_start;
  }

  unsigned long substeps() const { return substeps_; }  // Newmark steps, repeats included
  double solve_seconds() const { return solve_seconds_; }
  double output_seconds() const { return output_seconds_; }

 private:
  const fem::Model& model_;
  fem::Newmark& newmark_;
  fem::FrameLoad& frame_;
  Recorder& recorder_;
  fem::MeshSnapshots& snapshots_;
  const unsigned long snapshot_every_, series_every_;
  std::vector<double> displacement_, velocity_;
  VectorXd fluid_, load_, moved_, moved_velocity_;
  std::vector<double> pressure_;  // the last load's pressure per interface point
  const std::array<double, 2> support_velocity_;
  double time_ = 0.0, start_time_ = 0.0;  // at the end of the last step, and of the one before
  fem::Newmark::State start_;
  unsigned long taken_ = 0, substeps_ = 0;
  double solve_seconds_ = 0.0, output_seconds_ = 0.0;
};

int fem_main(int argc, char** argv) {
  const CommandLine cl = parse_command_line(
      argc, argv,
      {"structure_fem",
       "finite element structure solver (frames, plane elements, Newmark)",
       {{"--modes K",
         "print the K lowest natural frequencies (Hz) and write modes.csv, structure.h5"},
        {"--analysis A",
         "static or transient with the case's loads (default: coupled when the case has a "
         "fluid)"}}});
  const config::Case cfg = load_case(cl.case_file);
  if (!cfg.has_structure() || !cfg.structure().has_fem())
    throw UserError(cl.case_file + ": structure.fem missing (required by structure_fem)");
  const fem::Model model(cfg);
  const fem::Mesh& mesh = model.mesh();
  if (cl.extra.contains("--modes"))
    return run_modes(model, std::stoi(cl.extra.at("--modes")), cl.output_dir);

  const std::string analysis = cl.extra.contains("--analysis") ? cl.extra.at("--analysis")
                               : cfg.has_fluid()               ? "coupled"
                                                               : "transient";
  if (analysis == "static" && cfg.has_tank_motion())
    throw UserError(cl.case_file + ": tank_motion: a static analysis takes a tank at rest");
  Recorder recorder(cfg, model, cl.output_dir);
  fem::MeshSnapshots snapshots(model, cl.output_dir);
  fem::FrameLoad frame(cfg, model);
  const VectorXd tip = tip_load(cfg, model);
  if (analysis == "static") {
    const VectorXd prescribed = tip + model.gravity_load();
    const VectorXd u = fem::solve_static(model, prescribed);
    const auto [fx, fy] = resultant(mesh, prescribed);  // the load's, as a static run has no fluid
    recorder.record(0.0, u, VectorXd::Zero(u.size()), fx, fy);
    snapshots.write(0.0, u, VectorXd::Zero(u.size()));
    return 0;
  }
  if (analysis != "transient" && analysis != "coupled")
    throw UserError("--analysis takes static or transient, not '" + analysis + "'");

  // The body's initial velocity for every node, in the frame of the supports (at rest for
  // structures without moving supports).
  VectorXd v0 = VectorXd::Zero(mesh.dofs());
  const auto moving = support_velocity(cfg);
  for (int n = 0; n < mesh.nodes(); ++n) {
    v0[n * mesh.dofs_per_node] = cfg.body().initial_velocity().x() - moving[0];
    v0[n * mesh.dofs_per_node + 1] = cfg.body().initial_velocity().y() - moving[1];
  }
  fem::Newmark newmark(model, &v0);
  const int every = cfg.structure().fem().snapshot_every();
  const int series_every = cfg.structure().series_every();
  // A resumed run's series continues the first run's from the checkpoint (loaded below): the
  // rows and snapshot at its start belong to the first run.
  if (cl.restart_dir.empty()) {
    recorder.record(0.0, newmark.displacement(), newmark.velocity(), 0.0, 0.0);
    // A coupled run's snapshots all carry the fluid's load (none yet at t = 0).
    const VectorXd no_load = VectorXd::Zero(mesh.dofs());
    const std::vector<double> no_pressure(mesh.interface.size(), 0.0);
    snapshots.write(0.0, newmark.displacement(), newmark.velocity(),
                    analysis == "coupled"
                        ? std::optional<fem::MeshSnapshots::FluidLoad>({no_load, no_pressure})
                        : std::nullopt);
  }

  if (analysis == "transient") {
    const double dt0 =
        cfg.structure().fem().fixed_dt() > 0 ? cfg.structure().fem().fixed_dt() : model.stable_dt();
    double t = 0.0;
    VectorXd load(mesh.dofs());
    for (unsigned long step = 1; cfg.end_time() - t > 1e-12 * cfg.end_time(); ++step) {
      const double dt = fit_to_end(dt0, cfg.end_time() - t);
      load.noalias() = tip + frame.at(t + dt, newmark.displacement(), newmark.velocity());
      newmark.step(dt, load);
      t += dt;
      if (step % series_every == 0)
        recorder.record(t, newmark.displacement(), newmark.velocity(), 0.0, 0.0);
      if (step % every == 0) snapshots.write(t, newmark.displacement(), newmark.velocity());
    }
    return 0;
  }

  const config::Coupling& k = cfg.coupling();
  adapter::Participant participant(
      adapter::Role::Structure, "structure_fem", coupling_address(cl, k),
      {k.heartbeat_interval(), k.participant_timeout(), k.connect_timeout()});
  CoupledStructure coupled(cfg, model, newmark, frame, recorder, snapshots);
  try {  // a failure in setting up is this solver's failure too: the coupler is told
    std::vector<double> positions;
    for (std::size_t p = 0; p < mesh.interface.size(); ++p)
      for (int d = 0; d < 2; ++d)
        positions.push_back((d == 0 ? mesh.x : mesh.y)[mesh.interface[p]] +
                            mesh.interface_offsets[2 * p + d]);
    const adapter::Start start =
        adapter::restart(coupled, adapter::Role::Structure, cl.restart_dir, cl.restart_step);
    participant.initialize({2, positions, mesh.interface_normals, mesh.interface_areas,
                            mesh.segments, mean_spacing(mesh), model.corotational(), true});
    const double started = wall_seconds();
    const unsigned long steps = adapter::run(participant, coupled, start, cl.output_dir);
    std::fprintf(stderr,
                 "structure_fem: profile: %.1f s wall over %lu steps (%lu Newmark steps): loads "
                 "and solve %.2f, output %.2f, waiting for the coupler %.1f s\n",
                 wall_seconds() - started, steps, coupled.substeps(), coupled.solve_seconds(),
                 coupled.output_seconds(), participant.waiting_seconds());
  } catch (const std::exception& e) {
    participant.fail(e.what());
    throw;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return mpsfem::run_main("structure_fem", fem_main, argc, argv);
}
