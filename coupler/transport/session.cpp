#include "coupler/transport/session.hpp"

#include <chrono>
#include <cstdio>

#include "common/clock.hpp"
#include "common/interrupt.hpp"
#include "coupler/transport/finite.hpp"

namespace mpsfem::transport {

namespace {

std::chrono::milliseconds millis(double seconds) {
  return std::chrono::milliseconds(static_cast<long>(seconds * 1000.0));
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

std::string Session::describe(wire::Role role) const {
  const Peer& p = peer(role);
  std::string name = role_name(role);
  if (p.joined) name += " participant (" + p.hello.solver_name() + ")";
  return name;
}

void Session::refuse(const std::string& identity, wire::Error::Code code, const std::string& why) {
  wire::Envelope env;
  env.set_protocol_version(kProtocolVersion);
  env.mutable_error()->set_code(code);
  env.mutable_error()->set_message(why);
  hub_.send(identity, env);
  std::fprintf(stderr, "coupler: refused a participant: %s\n", why.c_str());
}

void Session::route(const std::string& identity, wire::Envelope& env, bool malformed) {
  for (wire::Role role : {wire::FLUID, wire::STRUCTURE}) {
    Peer& p = peer(role);
    if (!p.joined || p.identity != identity) continue;
    p.last_seen = Clock::now();
    if (malformed) throw PeerFailure(role, describe(role) + " sent a malformed message");
    if (env.protocol_version() != kProtocolVersion)
      throw PeerFailure(role, describe(role) + " switched to protocol version " +
                                  std::to_string(env.protocol_version()));
    if (env.has_error()) peer_lost(role, describe(role) + " failed: " + env.error().message());
    if (const std::string bad = first_non_finite(env); !bad.empty())
      throw PeerFailure(role, describe(role) + " sent a value that is not finite: " + bad);
    if (env.has_shutdown() && closing_) {
      p.done = true;
      return;
    }
    if (env.has_shutdown())
      peer_lost(role, describe(role) + " shut down: " + env.shutdown().reason());
    if (!env.has_heartbeat()) p.inbox.push_back(std::move(env));
    return;
  }
  // A stranger: only a hello is welcome, and only for a free role; a solver that failed before
  // its hello (setting up) ends the run as that solver's failure.
  if (!malformed && env.has_error() && env.error().code() == wire::Error::SOLVER_FAILURE &&
      (env.error().role() == wire::FLUID || env.error().role() == wire::STRUCTURE) &&
      !peer(env.error().role()).joined)
    throw PeerFailure(env.error().role(), std::string(role_name(env.error().role())) +
                                              " participant (" + env.error().solver_name() +
                                              ") failed before joining: " + env.error().message());
  if (malformed || !env.has_hello()) {
    refuse(identity, wire::Error::UNEXPECTED_MESSAGE,
           std::string("expected hello from a new participant, got ") +
               (malformed ? "a malformed message" : kind_name(env.body_case())));
    return;
  }
  if (env.protocol_version() != kProtocolVersion) {
    refuse(identity, wire::Error::PROTOCOL_VERSION,
           "participant " + env.hello().solver_name() + " speaks protocol version " +
               std::to_string(env.protocol_version()) + ", the coupler speaks " +
               std::to_string(kProtocolVersion));
    return;
  }
  if (const std::string bad = first_non_finite(env); !bad.empty()) {
    refuse(identity, wire::Error::UNEXPECTED_MESSAGE,
           "participant " + env.hello().solver_name() + " sent a value that is not finite: " + bad);
    return;
  }
  const wire::Role role = env.hello().role();
  if (role != wire::FLUID && role != wire::STRUCTURE) {
    refuse(identity, wire::Error::UNEXPECTED_MESSAGE, "hello names no role (fluid or structure)");
    return;
  }
  // A key admits its holder's role only: the structure's key cannot supply the fluid.
  if (hub_.secure() && hub_.key_holder() != role_name(role)) {
    refuse(identity, wire::Error::UNEXPECTED_MESSAGE,
           std::string("the ") + hub_.key_holder() + " key cannot join as the " + role_name(role) +
               "; " + env.hello().solver_name() + " refused");
    return;
  }
  Peer& p = peer(role);
  if (p.joined) {
    refuse(identity, wire::Error::DUPLICATE_ROLE,
           std::string("a ") + role_name(role) + " participant (" + p.hello.solver_name() +
               ") has already joined; " + env.hello().solver_name() + " refused");
    return;
  }
  p.identity = identity;
  p.hello = std::move(*env.mutable_hello());
  p.last_seen = Clock::now();
  p.joined = true;
}

void Session::check_awake(Clock::time_point since, double asked) {
  const double gap = seconds_since(since) - asked;
  if (gap > timing_.participant_timeout - timing_.heartbeat_interval) {
    stalled_for_ = gap;
    stalled_at_ = Clock::now();
  }
}

void Session::peer_lost(wire::Role role, const std::string& what) const {
  // A peer that gave up on a stopped coupler leaves within its own patience of the coupler's
  // return at the latest.
  if (stalled_for_ > 0.0 &&
      seconds_since(stalled_at_) < timing_.participant_timeout + timing_.heartbeat_interval)
    throw UserError("the coupler did not run for " + seconds_text(stalled_for_) +
                    " (stopped by a signal such as SIGSTOP or Ctrl-Z, or its machine suspended), "
                    "longer than its participants wait (coupling.participant_timeout " +
                    seconds_text(timing_.participant_timeout) + "), and " + what);
  throw PeerFailure(role, what);
}

void Session::pump() {
  std::string identity;
  wire::Envelope env;
  bool malformed = false;
  if (pumped_ != Clock::time_point{}) check_awake(pumped_, 0.0);
  const Clock::time_point asleep = Clock::now();
  const bool received = hub_.receive(identity, env, malformed, millis(timing_.heartbeat_interval));
  check_awake(asleep, timing_.heartbeat_interval);
  if (received) route(identity, env, malformed);
  heartbeat_.set_protocol_version(kProtocolVersion);
  heartbeat_.mutable_heartbeat();
  for (wire::Role role : {wire::FLUID, wire::STRUCTURE}) {
    Peer& p = peer(role);
    if (!p.joined || p.done) continue;
    if (seconds_since(p.last_seen) > timing_.participant_timeout)
      peer_lost(role, describe(role) + " has been silent for more than " +
                          seconds_text(timing_.participant_timeout));
    if (seconds_since(p.last_sent) >= timing_.heartbeat_interval) {
      if (!hub_.send(p.identity, heartbeat_)) peer_lost(role, describe(role) + " disconnected");
      p.last_sent = Clock::now();
    }
  }
  pumped_ = Clock::now();
}

void Session::accept() {
  const Clock::time_point start = Clock::now();
  while (!peer(wire::FLUID).joined || !peer(wire::STRUCTURE).joined) {
    throw_if_interrupted();
    if (seconds_since(start) > timing_.connect_timeout) {
      const wire::Role missing = peer(wire::FLUID).joined ? wire::STRUCTURE : wire::FLUID;
      throw PeerFailure(missing, std::string("no ") + role_name(missing) +
                                     " participant joined within " +
                                     seconds_text(timing_.connect_timeout));
    }
    pump();
  }
}

void Session::send(wire::Role role, wire::Envelope& env) {
  env.set_protocol_version(kProtocolVersion);
  Peer& p = peer(role);
  if (!hub_.send(p.identity, env)) peer_lost(role, describe(role) + " disconnected");
  p.last_sent = Clock::now();
}

wire::Envelope Session::expect(wire::Role role, wire::Envelope::BodyCase kind) {
  Peer& p = peer(role);
  while (p.inbox.empty()) pump();
  wire::Envelope env = std::move(p.inbox.front());
  p.inbox.pop_front();
  if (env.body_case() != kind)
    throw PeerFailure(role, describe(role) + " sent " + kind_name(env.body_case()) +
                                " where the protocol expects " + kind_name(kind));
  return env;
}

void Session::shutdown(const std::string& reason, bool failed) {
  wire::Envelope env;
  env.set_protocol_version(kProtocolVersion);
  if (failed) {
    env.mutable_error()->set_code(wire::Error::PEER_FAILURE);
    env.mutable_error()->set_message(reason);
  } else {
    env.mutable_shutdown()->set_reason(reason);
  }
  for (const Peer& p : peers_)
    if (p.joined) hub_.send(p.identity, env);
}

}  // namespace mpsfem::transport

namespace mpsfem::transport {

void Session::close() {
  closing_ = true;
  const Clock::time_point start = Clock::now();
  while (!(peer(wire::FLUID).done && peer(wire::STRUCTURE).done) &&
         seconds_since(start) < timing_.participant_timeout)
    pump();
}

}  // namespace mpsfem::transport
