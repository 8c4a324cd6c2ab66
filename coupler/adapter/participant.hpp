#pragma once
// The solver-side coupling API, the only coupling header a solver includes. In the spirit of
// preCICE's Participant, it speaks in plain arrays and hides the transport (ZeroMQ) and the
// wire format (Protocol Buffers):
//
//   Participant p(Role::Fluid, "my_solver", {endpoint, key_dir}, timing);
//   p.initialize(interface);                 // hello; returns once the coupler welcomes us
//   while (true) {
//     Decision d = p.negotiate(my_dt_max);   // Eq. 23 / subcycling, decided by the coupler
//     if (d.stop) break;
//     structure: p.write_state(u, v)        // at the start of the step
//     do {
//       fluid: p.read_state() ... solve ... p.write_load(pressure, force)
//       structure: p.read_load() ... solve d.subcycles steps
//                  if (p.implicit()) p.write_state(u, v)   // at the end of the step
//       if (p.converged()) break;           // always true in the explicit scheme
//       roll back to the start of the step
//     } while (true);
//     p.advance(d.dt);
//   }
//   p.finalize();
//
// Calls out of this order are a programming error (std::logic_error naming both calls). A
// heartbeat thread keeps the coupler informed while the solver computes; any failure of the
// coupler (silence, shutdown, error) surfaces as UserError from the call that waits.
#include <memory>
#include <span>
#include <string>

#include "common/address.hpp"
#include "coupler/transport/timing.hpp"

namespace mpsfem::adapter {

enum class Role { Fluid, Structure };

struct InterfaceMesh {
  int dimension = 2;
  std::span<const double> positions;       // reference configuration
  std::span<const double> normals;         // unit, out of the body into the fluid
  std::span<const double> areas;           // surface measure per point
  std::span<const unsigned> connectivity;  // optional surface segments
  double spacing = 0.0;                    // l0 for the fluid, node spacing for the structure
  bool follows_deformation = false;        // loads taken on the current surface (large rotations)
  bool loads_on_segments = false;  // a pressure integrated along connectivity, not per point
};

struct Decision {
  double dt = 0.0;
  unsigned subcycles = 1;
  bool stop = false;
  bool checkpoint = false;  // write a restart file after this step
};

// The structure's motion at this solver's interface points, dimension values per point: from
// the reference configuration, and velocity. Valid until the next call of the participant.
struct Motion {
  std::span<const double> displacement, velocity;
};

enum class LoadKind {
  Pressure,   // one value per point (consistent transfer, Eq. 26)
  NodalForce  // dimension values per point (conservative transfer)
};
struct Load {
  LoadKind kind;
  std::span<const double> values;  // valid until the next call of the participant
};

class Participant {
 public:
  // With a key folder the link is CURVE-authenticated: this role's pair and the coupler's
  // public key are read from it (docs/protocol.md, "Security").
  Participant(Role role, std::string solver_name, const Address& address, transport::Timing timing);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  void initialize(const InterfaceMesh& mesh);
  // From the coupler's welcome: the structure takes loads on its current surface (so the fluid
  // turns its normals for its own force), and whether the scheme iterates each step.
  bool follows_deformation() const;
  bool implicit() const;
  Decision negotiate(double dt_max);
  // Fluid: displacement and velocity of every interface particle for the coming step.
  Motion read_state();
  // Structure: the load for the coming step.
  Load read_load();
  void write_state(std::span<const double> displacement, std::span<const double> velocity);
  void write_load(std::span<const double> pressure, std::span<const double> total_force);
  // Implicit scheme: waits for the coupler's verdict on this iteration; false means roll back
  // to the start of the step and repeat it with the next state or load. Explicit: true.
  bool converged();
  void advance(double dt);
  // Continues a restarted run: the next negotiation is for `step`, at `time`.
  void resume(unsigned long step, double time);
  void finalize();
  // Tells the coupler this solver failed; never throws.
  void fail(const std::string& message) noexcept;

  double time() const;
  unsigned long step() const;
  unsigned iteration() const;  // of the step under way, implicit scheme
  // Wall seconds spent blocked on the coupler since initialize(): the other solver's work, the
  // mapping and the messages, as this solver sees them.
  double waiting_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpsfem::adapter
