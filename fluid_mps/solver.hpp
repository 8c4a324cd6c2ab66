#pragma once
// The MPS time step (Section 2.1): explicit gravity and viscosity, collision, number density,
// free surface, pressure Poisson equation with the mixed source term, pressure correction.
#include <span>
#include <string>
#include <vector>

#include "case.pb.h"
#include "common/checkpoint.hpp"
#include "common/tank_motion.hpp"
#include "fluid_mps/model.hpp"
#include "fluid_mps/neighbors.hpp"
#include "fluid_mps/pressure_solver.hpp"
#include "fluid_mps/scene.hpp"

namespace mpsfem::mps {

// Wall seconds of the last step, by phase (they add up to the step): the neighbour lists;
// collisions, number density and the free-surface test; the PPE's assembly; its
// preconditioner's set-up; the conjugate-gradient iterations; the fluid's reordering by cell
// and the outflow; the rest (explicit step, pressure gradient, shifting, checks).
struct StepTimes {
  double neighbors = 0, surface = 0, assembly = 0, setup = 0, solve = 0, reorder = 0, rest = 0;
  StepTimes& operator+=(const StepTimes& o) {
    neighbors += o.neighbors;
    surface += o.surface;
    assembly += o.assembly;
    setup += o.setup;
    solve += o.solve;
    reorder += o.reorder;
    rest += o.rest;
    return *this;
  }
};

class Solver {
 public:
  Solver(const config::Case& cfg, Scene scene);

  // Eq. 20 with the current velocities, or the free-fall speed over the water's height if larger.
  double stable_dt() const;
  // Prescribed motion of the body for the coming step, per interface particle (reference
  // displacement and velocity); ghosts follow their wall particle. `lead`: how far in time the
  // displacement is ahead of the step's start (the implicit scheme's end-of-step state: dt), so
  // that the body starts the step at displacement - lead velocity and moves on at its velocity.
  void set_body_motion(std::span<const double> displacement, std::span<const double> velocity,
                       double lead);
  // Whether the body's force takes the normals turned with the body (a structure that takes its
  // loads on its current surface) or the reference ones (a linear structure model).
  void set_turning_normals(bool turn) { turning_normals_ = turn; }
  // Advances by dt; throws UserError on a failed PPE, a NaN or a runaway particle.
  void step(double dt);

  // Restart files: the particles, the step counter, time and the last neighbour lists.
  void save(CheckpointWriter& w) const;
  void load(const CheckpointReader& r);

  // Puts back the particles at the start of the last step (after a failed one), for the record.
  void restore_last_good();
  // Implicit coupling: keep all of the state at the start of each step, so that repeat_step()
  // puts it back bit for bit (the particles, their order, the neighbour lists, time and step).
  void set_repeatable(bool on) { repeatable_ = on; }
  void repeat_step();

  // The pressure on the body's wetted face at each interface particle (the load the coupler
  // maps), and the force -sum p n A it exerts (with the normals turned as the body has turned).
  void interface_pressure(std::span<double> out) const;
  std::array<double, kDim> body_force() const;
  // Current outward normals of the interface particles (particles first_body + k), interleaved.
  const std::vector<double>& interface_normals() const { return body_normals_; }
  double probe_pressure(double x, double y) const;
  double front_x() const;        // largest x of fluid within 2 l0 of the floor, from the left wall
  double level(double x) const;  // highest fluid within l0 of x, above the tank floor
  double max_speed() const;

  const Particles& particles() const { return ps_; }
  const Scene& scene() const { return scene_; }
  const Model& model() const { return model_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const SolveStats& ppe_stats() const { return stats_; }
  const StepTimes& times() const { return times_; }
  double time() const { return time_; }
  TankMotion::Pose tank_pose() const { return tank_.pose(time_); }  // the frame results are in
  unsigned long steps() const { return steps_; }
  // Fluid particles that crossed a wall or the floor of the tank, or the body's wetted face, and
  // were put back, over all steps (keep_in_tank and keep_out_of_body in solver.cpp).
  unsigned long wall_returns() const { return wall_returns_; }

 private:
  // dt over a relaxation time of Eq. 8's source given in l0 / U (infinite for a time of 0).
  double step_over(double time, double dt) const;
  // The pressure at interface particle k carried out to its wetted face.
  double face_pressure(std::size_t k, const TankMotion::Frame& frame) const;
  void explicit_step(double dt);
  void collide(double dt);
  void number_density_and_surface();
  void assemble_ppe(double dt);
  void solve_ppe();
  void ghost_pressure();
  void correct(double dt);
  void shift(double dt);
  void keep_in_tank();
  void keep_out_of_body();
  void reorder_fluid();
  // Removes the fluid beyond fluid.outflow_x and the spray that flew out over a wall.
  void drain();
  void check_health() const;
  [[noreturn]] void fail(const char* who, std::size_t i, const std::string& what) const;

  const config::Case cfg_;  // a copy: the solver may outlive the case it came from
  Scene scene_;
  Particles& ps_;
  Model model_;
  NeighborList neighbors_;
  PressureSolver pressure_solver_;
  CsrMatrix ppe_;
  std::vector<double> rhs_, unknowns_;
  std::vector<std::int32_t> row_of_;  // particle -> PPE row, -1 for Dirichlet and ghosts
  std::vector<std::int32_t> particle_of_row_;
  std::array<std::vector<double>, kDim> scratch_;  // per-particle vector workspace
  struct StepStart {                               // the state when the last step began
    Particles particles;
    NeighborList neighbors;  // kept when repeatable_
    bool neighbors_built = false;
    double time = 0.0;
    unsigned long steps = 0;
    unsigned long wall_returns = 0;
  } start_;
  unsigned long wall_returns_ = 0;  // fluid particles put back across a wall, all steps
  bool repeatable_ = false;
  std::vector<double> body_reference_;  // positions of the body particles at t = 0
  std::vector<double> body_normals_;    // current normals of the interface particles
  std::vector<std::int32_t> order_;
  SolveStats stats_;
  StepTimes times_;
  const TankMotion tank_;         // gravity, and the tank's own motion as a body force
  double reference_speed_ = 0.0;  // sqrt(2 g H), H the height of the tallest water block
  double scene_speed_ = 0.0;      // U: the larger of reference_speed_ and the body's initial speed
  double runaway_speed_ = 0.0;    // a fluid particle faster than this stops the run
  double time_ = 0.0;
  unsigned long steps_ = 0;
  bool neighbors_built_ = false;
  bool turning_normals_ = false;
};

}  // namespace mpsfem::mps
