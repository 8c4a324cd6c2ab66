#pragma once
// A rigid body in the plane: three degrees of freedom (x, y, theta) about its centre, a surface
// of interface nodes on a circle or a polygon (its centre the centroid), its mass and moment of
// inertia given or from a density and the shape, gravity, optional fixed degrees of freedom,
// integrated by Newmark's average acceleration (Eqs. 14-15 with beta = 1/4, gamma = 1/2). In a
// moving tank (tank_motion) it moves in the tank's frame: the frame's body force at its centre, and
// the Euler moment -I alpha of the frame's angular acceleration (the centrifugal and Coriolis
// forces of a rigid body have no moment about its centre in the plane).
#include <Eigen/Dense>
#include <span>
#include <vector>

#include "case.pb.h"
#include "common/checkpoint.hpp"
#include "common/tank_motion.hpp"
#include "coupler/adapter/participant.hpp"

namespace mpsfem::rigid {

class RigidBody {
 public:
  explicit RigidBody(const config::Case& cfg);

  int nodes() const { return static_cast<int>(areas_.size()); }
  // Reference configuration of the interface, for the coupler's hello.
  const std::vector<double>& reference_positions() const { return positions0_; }
  const std::vector<double>& reference_normals() const { return normals0_; }
  const std::vector<double>& areas() const { return areas_; }
  const std::vector<unsigned>& segments() const { return segments_; }

  // Displacement from the reference and velocity of every node, interleaved (x, y).
  void interface_state(std::span<double> displacement, std::span<double> velocity) const;
  // Resultant (fx, fy, torque) of a load from the coupler, on the current configuration.
  Eigen::Vector3d resultant(const adapter::Load& load) const;
  // Eqs. 14-15: one step of dt, ending at t_end, under the given fluid load (gravity, and the
  // tank frame's forces at t_end, are added here).
  void step(double dt, const Eigen::Vector3d& fluid_load, double t_end);

  // The state at a step boundary, for an implicit coupling step to return to.
  struct State {
    Eigen::Vector3d q, v, a;
    bool started;
  };
  State state() const { return {q_, v_, a_, started_}; }
  void restore(const State& s) {
    q_ = s.q;
    v_ = s.v;
    a_ = s.a;
    started_ = s.started;
  }
  // Restart files: position, velocity, acceleration and whether the first load has come.
  void save(CheckpointWriter& w) const;
  void load(const CheckpointReader& r);

  const Eigen::Vector3d& q() const { return q_; }  // x, y, theta
  const Eigen::Vector3d& v() const { return v_; }
  const Eigen::Vector3d& a() const { return a_; }

 private:
  Eigen::Vector3d acceleration(const Eigen::Vector3d& fluid_load, double t) const;
  // A node at offset (ox, oy) from the centre q0_, its outward normal and wetted length.
  void add_node(double ox, double oy, double nx, double ny, double area);

  Eigen::Vector3d mass_;  // m, m, I
  Eigen::Vector3d free_;  // 1 for a free degree of freedom, 0 for a fixed one
  bool forced_ = false;   // moves at its initial velocity whatever the load
  TankMotion tank_;       // gravity, and the tank's own motion as a body force
  Eigen::Vector3d q0_, q_, v_, a_;
  bool started_ = false;
  std::vector<double> offsets_;  // node positions relative to the centre, reference
  std::vector<double> positions0_, normals0_, areas_;
  std::vector<unsigned> segments_;
};

}  // namespace mpsfem::rigid
