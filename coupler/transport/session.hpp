#pragma once
// The coupler's side of the conversation with its two participants: joining, per-peer ordered
// inboxes, heartbeats both ways and liveness. Any failure becomes a PeerFailure naming the peer,
// after which shutdown() tells the survivors to stop.
#include <array>
#include <deque>
#include <string>

#include "common/error.hpp"
#include "coupler/transport/link.hpp"
#include "coupler/transport/timing.hpp"

namespace mpsfem::transport {

struct PeerFailure : UserError {
  PeerFailure(wire::Role who, const std::string& what) : UserError(what), role(who) {}
  wire::Role role;
};

class Session {
 public:
  Session(Hub& hub, Timing timing) : hub_(hub), timing_(timing) {}

  // Waits until one FLUID and one STRUCTURE participant said hello with our protocol version;
  // a second participant with a taken role is refused and told why.
  void accept();
  const wire::Hello& hello(wire::Role role) const { return peer(role).hello; }
  bool joined(wire::Role role) const { return peer(role).joined; }

  void send(wire::Role role, wire::Envelope& env);
  // Next message from `role`, which must be of `kind`; heartbeats are consumed on the way and
  // messages from the other peer are queued in order.
  wire::Envelope expect(wire::Role role, wire::Envelope::BodyCase kind);
  // Tells every joined peer to stop (error when failed names the cause), best effort.
  void shutdown(const std::string& reason, bool failed);
  // After the last step: waits (up to the participant timeout) for both peers' goodbyes.
  void close();

 private:
  struct Peer {
    std::string identity;
    wire::Hello hello;
    Clock::time_point last_seen{};
    Clock::time_point last_sent{};
    std::deque<wire::Envelope> inbox;
    bool joined = false;
    bool done = false;  // said goodbye after the run
  };
  Peer& peer(wire::Role role) { return peers_[role == wire::FLUID ? 0 : 1]; }
  const Peer& peer(wire::Role role) const { return peers_[role == wire::FLUID ? 0 : 1]; }
  // Receives for up to one heartbeat interval, routing what arrives; checks liveness.
  void pump();
  // Notes when the coupler's clock moved on by more than the participants' patience allows
  // beyond `asked` (the wait it asked for) since `since`: the coupler was not running (stopped
  // by a signal, its machine suspended), and sent no heartbeat meanwhile.
  void check_awake(Clock::time_point since, double asked);
  // The peer `role` left or fell silent: its failure, unless it left because the coupler had
  // stopped, which is then the coupler's failure (UserError).
  [[noreturn]] void peer_lost(wire::Role role, const std::string& what) const;
  void route(const std::string& identity, wire::Envelope& env, bool malformed);
  void refuse(const std::string& identity, wire::Error::Code code, const std::string& why);
  std::string describe(wire::Role role) const;

  Hub& hub_;
  Timing timing_;
  std::array<Peer, 2> peers_;
  wire::Envelope heartbeat_;
  Clock::time_point pumped_{};  // the end of the last pump(); unset before the first
  double stalled_for_ = 0.0;    // the coupler's last stop longer than the peers' patience, s
  Clock::time_point stalled_at_{};
  bool closing_ = false;
};

}  // namespace mpsfem::transport
