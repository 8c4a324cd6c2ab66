#include "fluid_mps/output.hpp"

#include <cmath>
#include <limits>

namespace mpsfem::mps {

namespace {

// The interface particles a transducer at `at` of this width covers: the particle nearest to it,
// and those whose stretch's middle lies within width / 2 of that particle's along the outline
// (around the closing point of a closed outline too).
std::vector<std::size_t> sensor_members(const config::PressureSensor& sensor, const Scene& scene,
                                        const std::vector<double>& arc) {
  const std::size_t m = scene.interface_count;
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < m; ++k) {
    const double d = std::hypot(scene.interface_reference[kDim * k] - sensor.at().x(),
                                scene.interface_reference[kDim * k + 1] - sensor.at().y());
    if (d < best) {
      best = d;
      nearest = k;
    }
  }
  const double length = arc.back() + 0.5 * scene.interface_areas.back();
  const bool closed = scene.interface_neighbors[0] != 0;  // an open outline's end is its own
  std::vector<std::size_t> members;
  for (std::size_t k = 0; k < m; ++k) {
    double along = std::fabs(arc[k] - arc[nearest]);
    if (closed) along = std::min(along, length - along);
    if (k == nearest || along <= 0.5 * sensor.width()) members.push_back(k);
  }
  return members;
}

}  // namespace

Output::Output(const config::Case& cfg, const Scene& scene, const std::string& dir)
    : cfg_(cfg), snapshots_(dir + "/fluid.h5") {
  std::vector<std::string> columns = {"t", "dt", "ppe_iterations", "ppe_residual", "u_max"};
  for (const config::Probe& p : cfg.fluid().probes()) columns.push_back("p_" + p.name());
  if (cfg.fluid().track_front()) columns.push_back("front_x");
  for (const config::LevelGauge& g : cfg.fluid().gauges()) columns.push_back("level_" + g.name());
  if (cfg.has_body()) {
    columns.push_back("fx_" + cfg.body().name());
    columns.push_back("fy_" + cfg.body().name());
    // The interface in its order around the outline: s at the middle of each particle's stretch.
    const std::size_t m = scene.interface_count;
    arc_.resize(m);
    for (std::size_t k = 0; k < m; ++k)
      arc_[k] = k == 0
                    ? 0.5 * scene.interface_areas[0]
                    : arc_[k - 1] + 0.5 * (scene.interface_areas[k - 1] + scene.interface_areas[k]);
    for (const config::PressureSensor& sensor : cfg.body().pressure_sensors()) {
      columns.push_back("ps_" + sensor.name());
      sensors_.push_back(sensor_members(sensor, scene, arc_));
    }
    face_pressure_.resize(m);
    surface_ = std::make_unique<Snapshots>(dir + "/surface.h5", "Polyline", 2);
    std::vector<int> segments;
    for (std::size_t k = 0; k < m; ++k) {
      const auto next = static_cast<std::size_t>(scene.interface_neighbors[2 * k + 1]);
      if (next != k) segments.insert(segments.end(), {static_cast<int>(k), static_cast<int>(next)});
    }
    surface_->set_connectivity(segments);
  }
  // The results are in the tank's frame; where the tank is (m, rad, at the row's time).
  if (cfg.has_tank_motion()) columns.insert(columns.end(), {"tank_x", "tank_y", "tank_angle"});
  series_ =
      std::make_unique<TimeSeries>(dir + "/fluid_series.csv", dir + "/fluid_series.h5", columns);
  row_.resize(columns.size());
}

void Output::record(const Solver& s, double dt) {
  std::size_t c = 0;
  row_[c++] = s.time();
  row_[c++] = dt;
  row_[c++] = s.ppe_stats().iterations;
  row_[c++] = s.ppe_stats().residual;
  row_[c++] = s.max_speed();
  for (const config::Probe& p : cfg_.fluid().probes())
    row_[c++] = s.probe_pressure(p.point().x(), p.point().y());
  if (cfg_.fluid().track_front()) row_[c++] = s.front_x();
  for (const config::LevelGauge& g : cfg_.fluid().gauges()) row_[c++] = s.level(g.x());
  if (cfg_.has_body()) {
    const auto f = s.body_force();
    row_[c++] = f[0];
    row_[c++] = f[1];
    if (!sensors_.empty()) s.interface_pressure(face_pressure_);
    const std::vector<double>& areas = s.scene().interface_areas;
    for (const std::vector<std::size_t>& members : sensors_) {
      double force = 0.0, length = 0.0;
      for (const std::size_t k : members) {
        force += face_pressure_[k] * areas[k];
        length += areas[k];
      }
      row_[c++] = force / length;
    }
  }
  if (cfg_.has_tank_motion()) {
    const TankMotion::Pose pose = s.tank_pose();
    row_[c++] = pose.x;
    row_[c++] = pose.y;
    row_[c++] = pose.angle;
  }
  series_->append(row_);
}

void Output::snapshot(const Solver& s) {
  const Particles& ps = s.particles();
  const std::size_t n = ps.size();
  snapshots_.begin(s.time(), n);
  for_each_state_field(
      ps, [&](const char* name, const std::vector<double>& v) { snapshots_.write(name, v); });
  snapshots_.write_vector("velocity", ps.u[0], ps.u[1]);
  // The interface: each interface particle's current outward normal (0 elsewhere), so that
  // ParaView can draw the load -p n on the body beside the pressure.
  normal_[0].assign(n, 0.0);
  normal_[1].assign(n, 0.0);
  const std::vector<double>& normals = s.interface_normals();
  for (std::size_t k = 0; k < normals.size() / kDim; ++k)
    for (int d = 0; d < kDim; ++d) normal_[d][ps.first_body + k] = normals[k * kDim + d];
  snapshots_.write_vector("normal", normal_[0], normal_[1]);
  ints_.resize(n);
  for (std::size_t i = 0; i < n; ++i) ints_[i] = static_cast<int>(ps.kind[i]);
  snapshots_.write("kind", ints_);
  for (std::size_t i = 0; i < n; ++i) ints_[i] = ps.surface[i];
  snapshots_.write("surface", ints_);
  snapshots_.end();
  if (!surface_) return;
  const std::size_t m = s.scene().interface_count, first = ps.first_body;
  const auto span = [&](const std::vector<double>& v) {
    return std::span<const double>(v.data() + first, m);
  };
  surface_->begin(s.time(), m);
  surface_->write("x", span(ps.r[0]));
  surface_->write("y", span(ps.r[1]));
  surface_->write("s", arc_);
  s.interface_pressure(face_pressure_);
  surface_->write("p", face_pressure_);
  for (int d = 0; d < kDim; ++d) normal_[d].resize(m);  // the particles' workspace, reused
  for (std::size_t k = 0; k < m; ++k)
    for (int d = 0; d < kDim; ++d) normal_[d][k] = normals[k * kDim + d];
  surface_->write_vector("normal", normal_[0], normal_[1]);
  surface_->end();
}

}  // namespace mpsfem::mps
