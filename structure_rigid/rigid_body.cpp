#include "structure_rigid/rigid_body.hpp"

#include <cmath>
#include <numbers>

#include "common/shapes.hpp"

namespace mpsfem::rigid {

RigidBody::RigidBody(const config::Case& cfg) : tank_(cfg) {
  const config::RigidStructure& r = cfg.structure().rigid();
  const config::Body& body = cfg.body();
  forced_ = r.forced_motion();
  free_ = {r.fix_x() ? 0.0 : 1.0, r.fix_y() ? 0.0 : 1.0, r.fix_rotation() ? 0.0 : 1.0};
  // The surface about the centre (a circle's, a polygon's centroid), and the section's area and
  // polar moment for a body given by its density.
  double area = 0.0, polar = 0.0;
  if (has_outline(body)) {
    // The interface nodes are the fluid's wall particles (the same layer, fluid.l0 apart and
    // l0 / 2 inside the outline): KFBI pairs each particle with its own node, at any corner.
    const geometry::Outline v = body_outline(body);
    const geometry::Point2 c = geometry::centroid(v);
    q0_ = {c[0], c[1], 0.0};
    area = geometry::signed_area(v);
    polar = geometry::polar_moment(v);
    const double l0 = cfg.fluid().l0();
    const geometry::Layer layer = geometry::inner_layer(v, 0.5 * l0, l0);
    for (std::size_t i = 0; i < layer.points.size(); ++i) {
      const auto& a = layer.area_vectors[i];
      const double length = std::hypot(a[0], a[1]);
      add_node(layer.points[i][0] - c[0], layer.points[i][1] - c[1], a[0] / length, a[1] / length,
               length);
    }
  } else {
    const config::Circle& c = body.circle();
    q0_ = {c.center().x(), c.center().y(), 0.0};
    const double radius = c.radius();
    area = std::numbers::pi * radius * radius;
    polar = 0.5 * area * radius * radius;
    const int n = r.surface_nodes();
    for (int i = 0; i < n; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / n;
      const double nx = std::cos(phi), ny = std::sin(phi);
      add_node(radius * nx, radius * ny, nx, ny, 2.0 * std::numbers::pi * radius / n);
    }
  }
  const auto n = static_cast<unsigned>(areas_.size());
  for (unsigned i = 0; i < n; ++i) segments_.insert(segments_.end(), {i, (i + 1) % n});
  mass_ = r.has_density()
              ? Eigen::Vector3d(r.density() * area, r.density() * area, r.density() * polar)
              : Eigen::Vector3d(r.mass(), r.mass(), r.moment_of_inertia());
  q_ = q0_;
  v_ = Eigen::Vector3d(body.initial_velocity().x(), body.initial_velocity().y(), 0.0)
           .cwiseProduct(free_);
  a_ = acceleration(Eigen::Vector3d::Zero(), 0.0);  // replaced by the first step's load
}

void RigidBody::add_node(double ox, double oy, double nx, double ny, double area) {
  offsets_.insert(offsets_.end(), {ox, oy});
  positions0_.insert(positions0_.end(), {q0_.x() + ox, q0_.y() + oy});
  normals0_.insert(normals0_.end(), {nx, ny});
  areas_.push_back(area);
}

void RigidBody::interface_state(std::span<double> displacement, std::span<double> velocity) const {
  const double c = std::cos(q_.z()), s = std::sin(q_.z());
  for (int i = 0; i < nodes(); ++i) {
    const double ox = offsets_[2 * i], oy = offsets_[2 * i + 1];
    const double rx = c * ox - s * oy, ry = s * ox + c * oy;  // rotated offset
    displacement[2 * i] = q_.x() + rx - positions0_[2 * i];
    displacement[2 * i + 1] = q_.y() + ry - positions0_[2 * i + 1];
    velocity[2 * i] = v_.x() - v_.z() * ry;
    velocity[2 * i + 1] = v_.y() + v_.z() * rx;
  }
}

Eigen::Vector3d RigidBody::resultant(const adapter::Load& load) const {
  const double c = std::cos(q_.z()), s = std::sin(q_.z());
  const bool pressure = load.kind == adapter::LoadKind::Pressure;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int i = 0; i < nodes(); ++i) {
    const double ox = offsets_[2 * i], oy = offsets_[2 * i + 1];
    const double rx = c * ox - s * oy, ry = s * ox + c * oy;
    double fx, fy;
    if (pressure) {  // -p n A on the rotated surface
      const double nx = normals0_[2 * i], ny = normals0_[2 * i + 1];
      fx = -load.values[i] * (c * nx - s * ny) * areas_[i];
      fy = -load.values[i] * (s * nx + c * ny) * areas_[i];
    } else {
      fx = load.values[2 * i];
      fy = load.values[2 * i + 1];
    }
    f += Eigen::Vector3d(fx, fy, rx * fy - ry * fx);
  }
  return f;
}

Eigen::Vector3d RigidBody::acceleration(const Eigen::Vector3d& fluid_load, double t) const {
  if (forced_) return Eigen::Vector3d::Zero();
  // Gravity, and in a moving tank the frame's forces at time t (the step's end, where Newmark's
  // average acceleration takes the load) with the centre's position and velocity of the step's
  // start (in a tank at rest the frame's force is gravity alone).
  const TankMotion::Frame f = tank_.frame(t);
  const auto b = f.body_force({q_.x(), q_.y()}, {v_.x(), v_.y()});
  const Eigen::Vector3d body(mass_.x() * b[0], mass_.y() * b[1], -mass_.z() * f.alpha);
  return (fluid_load + body).cwiseQuotient(mass_).cwiseProduct(free_);
}

void RigidBody::step(double dt, const Eigen::Vector3d& fluid_load, double t_end) {
  const Eigen::Vector3d a_new = acceleration(fluid_load, t_end);
  // The load at t = 0 is first known now: Eq. 12 at t = 0 gives the initial acceleration.
  if (!started_) a_ = a_new;
  started_ = true;
  // Eq. 15 with beta = 1/4, then Eq. 14 with gamma = 1/2.
  q_ += dt * v_ + 0.25 * dt * dt * (a_ + a_new);
  v_ += 0.5 * dt * (a_ + a_new);
  a_ = a_new;
}

}  // namespace mpsfem::rigid

namespace mpsfem::rigid {

void RigidBody::save(CheckpointWriter& w) const {
  w.put("q", std::span<const double>(q_.data(), 3));
  w.put("v", std::span<const double>(v_.data(), 3));
  w.put("a", std::span<const double>(a_.data(), 3));
  w.put("started", started_ ? 1.0 : 0.0);
}

void RigidBody::load(const CheckpointReader& r) {
  const auto q = r.get("q", 3), v = r.get("v", 3), a = r.get("a", 3);
  q_ = Eigen::Vector3d(q[0], q[1], q[2]);
  v_ = Eigen::Vector3d(v[0], v[1], v[2]);
  a_ = Eigen::Vector3d(a[0], a[1], a[2]);
  started_ = r.scalar("started") != 0.0;
}

}  // namespace mpsfem::rigid
