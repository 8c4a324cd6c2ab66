#include "coupler/adapter/participant.hpp"

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "common/clock.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "coupler/transport/link.hpp"

namespace mpsfem::adapter {

using transport::Clock;

namespace {

// Where the participant is in the step's sequence (docs/protocol.md), for the call-order checks.
enum class Phase {
  Created,    // before initialize()
  Idle,       // between steps: negotiate() next
  Stepping,   // the step was decided: the structure writes its state, the fluid reads one
  StateSent,  // structure: its start-of-step state is out; read_load() next
  Loaded,     // fluid: has read its state; structure: has read its load
  Answered,   // fluid: wrote its load; structure (implicit): wrote its end-of-step state
  Converged,  // the coupler took the step: advance() next
  Stopped,    // the coupler ended the run: finalize() next
};

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::Created:
      return "before initialize()";
    case Phase::Idle:
      return "between steps";
    case Phase::Stepping:
      return "at the start of a step";
    case Phase::StateSent:
      return "after write_state()";
    case Phase::Loaded:
      return "after reading the step's input";
    case Phase::Answered:
      return "after answering the step's input";
    case Phase::Converged:
      return "after converged()";
    case Phase::Stopped:
      return "after the coupler's stop";
  }
  return "?";
}

}  // namespace

struct Participant::Impl {
  Impl(Role r, std::string name, const Address& address, transport::Timing t)
      : role(r == Role::Fluid ? wire::FLUID : wire::STRUCTURE),
        name(std::move(name)),
        timing(t),
        context(1),
        link(context, address, transport::role_name(role)) {}

  ~Impl() {
    running = false;
    if (heartbeat.joinable()) heartbeat.join();
  }

  void heartbeat_loop();
  void send(wire::Envelope& env);
  // Blocks for the next non-heartbeat message, which must be of `kind`.
  wire::Envelope& receive(wire::Envelope::BodyCase kind, double timeout);
  // UserError unless a message of the coupler is for this step and iteration.
  void check_iteration(const char* what, unsigned long for_step, unsigned for_iteration) const;
  // std::logic_error unless the participant is in one of the phases `call` needs.
  void require(const char* call, std::initializer_list<Phase> allowed) const;

  wire::Role role;
  std::string name;
  transport::Timing timing;
  zmq::context_t context;
  transport::Link link;
  std::mutex link_mutex;  // the heartbeat thread and the solver share the socket
  std::atomic<bool> running{true};
  std::thread heartbeat;
  wire::Envelope beat;
  Clock::time_point beat_sent{};  // guarded by link_mutex
  // Sends a heartbeat when one is due; the caller holds link_mutex.
  void beat_if_due();
  wire::Envelope in, out;
  wire::Welcome welcome;
  std::size_t points = 0;  // interface size, for length checks
  int dimension = 2;
  double time = 0.0;
  unsigned long step = 0;
  unsigned iteration = 0;
  double waiting = 0.0;
  bool finalized = false;
  Phase phase = Phase::Created;
};

void Participant::Impl::require(const char* call, std::initializer_list<Phase> allowed) const {
  for (Phase p : allowed)
    if (p == phase) return;
  throw std::logic_error(std::string("coupling adapter: ") + call + " called " + phase_name(phase) +
                         " (docs/protocol.md gives the order)");
}

void Participant::Impl::beat_if_due() {
  const Clock::time_point now = Clock::now();
  if (std::chrono::duration<double>(now - beat_sent).count() < timing.heartbeat_interval) return;
  beat.set_protocol_version(transport::kProtocolVersion);
  beat.mutable_heartbeat();
  link.send(beat);
  beat_sent = now;
}

// While the solver computes. While it waits on the coupler, its receive loop holds the socket
// nearly all the time and beats itself: a mutex is not fair, and this thread, waiting on it
// behind a loop that takes it again at once, once went without a turn for 3 s, so that the
// coupler found a waiting fluid silent.
void Participant::Impl::heartbeat_loop() {
  while (running) {
    {
      std::lock_guard lock(link_mutex);
      beat_if_due();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Participant::Impl::send(wire::Envelope& env) {
  env.set_protocol_version(transport::kProtocolVersion);
  std::lock_guard lock(link_mutex);
  link.send(env);
}

wire::Envelope& Participant::Impl::receive(wire::Envelope::BodyCase kind, double timeout) {
  const Clock::time_point start = Clock::now();
  Clock::time_point last = start;
  while (true) {
    // A signal does not end a coupled participant here: the coupler, signalled too, ends the run
    // at the next step boundary with restart files; if it is gone, the silence timeout below does.
    // Before the welcome there is no run to end together: a signal ends the wait.
    if (kind == wire::Envelope::kWelcome) throw_if_interrupted();
    bool got = false;
    {
      std::lock_guard lock(link_mutex);
      got = link.receive(in, std::chrono::milliseconds(10));
      beat_if_due();
    }
    if (!got) {
      if (std::chrono::duration<double>(Clock::now() - last).count() > timeout)
        throw UserError("the coupler has been silent for more than " + seconds_text(timeout) +
                        "; it is gone or the endpoint is wrong");
      continue;
    }
    last = Clock::now();
    if (in.has_heartbeat()) continue;
    if (in.has_error()) throw UserError("the coupler reports: " + in.error().message());
    if (in.has_shutdown()) throw UserError("the coupler shut down: " + in.shutdown().reason());
    if (in.protocol_version() != transport::kProtocolVersion)
      throw UserError("the coupler speaks protocol version " +
                      std::to_string(in.protocol_version()) + ", this solver speaks " +
                      std::to_string(transport::kProtocolVersion));
    if (in.body_case() != kind)
      throw UserError(std::string("the coupler sent ") + transport::kind_name(in.body_case()) +
                      " where the protocol expects " + transport::kind_name(kind));
    waiting += std::chrono::duration<double>(Clock::now() - start).count();
    return in;
  }
}

void Participant::Impl::check_iteration(const char* what, unsigned long for_step,
                                        unsigned for_iteration) const {
  if (for_step != step || for_iteration != iteration)
    throw UserError(std::string("the coupler sent the ") + what + " of step " +
                    std::to_string(for_step) + ", iteration " + std::to_string(for_iteration) +
                    " while this solver is at step " + std::to_string(step) + ", iteration " +
                    std::to_string(iteration));
}

Participant::Participant(Role role, std::string solver_name, const Address& address,
                         transport::Timing timing)
    : impl_(std::make_unique<Impl>(role, std::move(solver_name), address, timing)) {}

Participant::~Participant() = default;

void Participant::initialize(const InterfaceMesh& mesh) {
  Impl& m = *impl_;
  m.require("initialize()", {Phase::Created});
  m.dimension = mesh.dimension;
  m.points = mesh.positions.size() / mesh.dimension;
  if (mesh.normals.size() != mesh.positions.size() || mesh.areas.size() != m.points)
    throw std::logic_error("interface arrays of different lengths");
  wire::Hello& hello = *m.out.mutable_hello();
  hello.set_role(m.role);
  hello.set_solver_name(m.name);
  hello.set_solver_version(MPSFEM_VERSION);
  wire::Interface& iface = *hello.mutable_interface();
  iface.set_dimension(mesh.dimension);
  iface.set_spacing(mesh.spacing);
  iface.set_follows_deformation(mesh.follows_deformation);
  iface.set_loads_on_segments(mesh.loads_on_segments);
  iface.mutable_positions()->Add(mesh.positions.begin(), mesh.positions.end());
  iface.mutable_normals()->Add(mesh.normals.begin(), mesh.normals.end());
  iface.mutable_areas()->Add(mesh.areas.begin(), mesh.areas.end());
  iface.mutable_connectivity()->Add(mesh.connectivity.begin(), mesh.connectivity.end());
  m.send(m.out);
  m.heartbeat = std::thread(&Impl::heartbeat_loop, &m);
  m.welcome = m.receive(wire::Envelope::kWelcome, m.timing.connect_timeout).welcome();
  m.waiting = 0.0;  // the start-up wait is not the run's
  m.phase = Phase::Idle;
}

bool Participant::follows_deformation() const {
  return impl_->welcome.follows_deformation();
}
bool Participant::implicit() const {
  return impl_->welcome.implicit();
}

Decision Participant::negotiate(double dt_max) {
  Impl& m = *impl_;
  m.require("negotiate()", {Phase::Idle});
  wire::DtProposal& p = *m.out.mutable_dt_proposal();
  p.set_step(m.step);
  p.set_time(m.time);
  p.set_dt_max(dt_max);
  m.send(m.out);
  const wire::DtDecision& d =
      m.receive(wire::Envelope::kDtDecision, m.timing.participant_timeout).dt_decision();
  if (d.step() != m.step)
    throw UserError("the coupler decided step " + std::to_string(d.step()) +
                    " while this solver is at " + std::to_string(m.step));
  m.phase = d.stop() ? Phase::Stopped : Phase::Stepping;
  return {d.dt(), m.role == wire::STRUCTURE ? std::max(1u, d.subcycles()) : 1u, d.stop(),
          d.checkpoint()};
}

Motion Participant::read_state() {
  Impl& m = *impl_;
  m.require("read_state()", {Phase::Stepping});
  const wire::InterfaceState& s =
      m.receive(wire::Envelope::kState, m.timing.participant_timeout).state();
  const std::size_t n = m.points * m.dimension;
  if (static_cast<std::size_t>(s.displacement_size()) != n ||
      static_cast<std::size_t>(s.velocity_size()) != n)
    throw UserError("the coupler sent a state of " + std::to_string(s.displacement_size()) +
                    " values for " + std::to_string(n) + " interface values");
  m.check_iteration("state", s.step(), s.iteration());
  m.phase = Phase::Loaded;
  return {std::span(s.displacement().data(), n), std::span(s.velocity().data(), n)};
}

Load Participant::read_load() {
  Impl& m = *impl_;
  m.require("read_load()", {Phase::StateSent});
  const wire::InterfaceLoad& l =
      m.receive(wire::Envelope::kLoad, m.timing.participant_timeout).load();
  const bool pressure = static_cast<std::size_t>(l.pressure_size()) == m.points;
  const bool force = static_cast<std::size_t>(l.nodal_force_size()) == m.points * m.dimension;
  if (pressure == force)
    throw UserError("the coupler sent a load of " + std::to_string(l.pressure_size()) +
                    " pressures and " + std::to_string(l.nodal_force_size()) +
                    " force values for " + std::to_string(m.points) + " interface nodes");
  m.check_iteration("load", l.step(), l.iteration());
  m.phase = Phase::Loaded;
  if (pressure) return {LoadKind::Pressure, std::span(l.pressure().data(), m.points)};
  return {LoadKind::NodalForce, std::span(l.nodal_force().data(), m.points * m.dimension)};
}

void Participant::write_state(std::span<const double> displacement,
                              std::span<const double> velocity) {
  Impl& m = *impl_;
  // At the start of the step, and in the implicit scheme again at its end.
  m.require("write_state()", m.welcome.implicit()
                                 ? std::initializer_list{Phase::Stepping, Phase::Loaded}
                                 : std::initializer_list{Phase::Stepping});
  wire::InterfaceState& s = *m.out.mutable_state();
  s.set_step(m.step);
  s.set_time(m.time);
  s.set_iteration(m.iteration);
  s.mutable_displacement()->Assign(displacement.begin(), displacement.end());
  s.mutable_velocity()->Assign(velocity.begin(), velocity.end());
  m.send(m.out);
  m.phase = m.phase == Phase::Stepping ? Phase::StateSent : Phase::Answered;
}

void Participant::write_load(std::span<const double> pressure,
                             std::span<const double> total_force) {
  Impl& m = *impl_;
  m.require("write_load()", {Phase::Loaded});
  wire::InterfaceLoad& l = *m.out.mutable_load();
  l.set_step(m.step);
  l.set_time(m.time);
  l.set_iteration(m.iteration);
  l.mutable_pressure()->Assign(pressure.begin(), pressure.end());
  l.mutable_total_force()->Assign(total_force.begin(), total_force.end());
  m.send(m.out);
  m.phase = Phase::Answered;
}

bool Participant::converged() {
  Impl& m = *impl_;
  // The structure of the explicit scheme has nothing more to say once it has its load.
  const bool done_structure = m.role == wire::STRUCTURE && !m.welcome.implicit();
  m.require("converged()", {done_structure ? Phase::Loaded : Phase::Answered});
  if (!m.welcome.implicit()) {
    m.phase = Phase::Converged;
    return true;
  }
  const wire::Convergence& c =
      m.receive(wire::Envelope::kConvergence, m.timing.participant_timeout).convergence();
  m.check_iteration("convergence", c.step(), c.iteration());
  if (!c.repeat()) {
    m.phase = Phase::Converged;
    return true;
  }
  ++m.iteration;
  m.phase = m.role == wire::STRUCTURE ? Phase::StateSent : Phase::Stepping;
  return false;
}

void Participant::advance(double dt) {
  Impl& m = *impl_;
  m.require("advance()", {Phase::Converged});
  m.time += dt;
  ++m.step;
  m.iteration = 0;
  m.phase = Phase::Idle;
}

void Participant::resume(unsigned long step, double time) {
  impl_->require("resume()", {Phase::Idle});
  impl_->step = step;
  impl_->time = time;
}

void Participant::finalize() {
  Impl& m = *impl_;
  if (m.finalized) return;
  m.require("finalize()", {Phase::Stopped});
  m.finalized = true;
  m.out.mutable_shutdown()->set_reason("done");
  m.send(m.out);
  m.running = false;
}

void Participant::fail(const std::string& message) noexcept {
  Impl& m = *impl_;
  try {
    if (m.finalized) return;
    m.finalized = true;
    m.out.mutable_error()->set_code(wire::Error::SOLVER_FAILURE);
    m.out.mutable_error()->set_message(message);
    m.out.mutable_error()->set_role(m.role);
    m.out.mutable_error()->set_solver_name(m.name);
    m.send(m.out);
  } catch (...) {
  }
  m.running = false;
}

double Participant::time() const {
  return impl_->time;
}
unsigned long Participant::step() const {
  return impl_->step;
}
unsigned Participant::iteration() const {
  return impl_->iteration;
}
double Participant::waiting_seconds() const {
  return impl_->waiting;
}

}  // namespace mpsfem::adapter
