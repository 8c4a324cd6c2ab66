#pragma once
// ZeroMQ transport of protocol envelopes. The coupler owns one ROUTER socket (Hub) that every
// participant's DEALER socket (Link) connects to; one frame carries one serialized Envelope.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <zmq.hpp>

#include "common/address.hpp"
#include "coupling.pb.h"

namespace mpsfem::transport {

inline constexpr std::uint32_t kProtocolVersion = 2;
// Largest frame accepted from a peer: a hostile length field cannot make us allocate more.
inline constexpr std::int64_t kMaxMessageBytes = 256ll << 20;

using Clock = std::chrono::steady_clock;

const char* kind_name(wire::Envelope::BodyCase kind);
const char* role_name(wire::Role role);

// Serializes into a buffer kept across calls; parses with a size check.
class Codec {
 public:
  zmq::message_t encode(const wire::Envelope& env);
  // False when the frame is not a valid Envelope.
  static bool decode(const zmq::message_t& frame, wire::Envelope& env);

 private:
  std::string buffer_;
};

class Gatekeeper;

class Hub {
 public:
  // Binds; throws UserError when the endpoint is malformed or already in use, or is tcp without
  // keys. A peer that sends a message longer than max_message_bytes is disconnected by ZeroMQ
  // before any of it is read or parsed, so no message can hold the coupler up for longer than
  // parsing that many bytes takes. With keys only the run's participants get through the
  // handshake.
  Hub(zmq::context_t& context, const Address& address,
      std::int64_t max_message_bytes = kMaxMessageBytes);
  ~Hub();
  // False when the peer is gone (the frame could not be routed).
  bool send(const std::string& peer, const wire::Envelope& env);
  // Waits up to timeout. Returns false on timeout; sets malformed for an undecodable frame.
  bool receive(std::string& peer, wire::Envelope& env, bool& malformed,
               std::chrono::milliseconds timeout);
  // Whose key the last received message's connection holds ("fluid", "structure"); empty
  // without CURVE.
  const std::string& key_holder() const { return key_holder_; }
  bool secure() const { return gatekeeper_ != nullptr; }

 private:
  zmq::socket_t socket_;
  std::unique_ptr<Gatekeeper> gatekeeper_;
  Codec codec_;
  std::string key_holder_;
};

class Link {
 public:
  // `holder` names the key pair this side presents ("fluid", "structure").
  Link(zmq::context_t& context, const Address& address, const std::string& holder);
  // After a signal, what is still queued gets a short linger only: a participant told to stop
  // while no coupler listens ends within a second of the signal, not after a full linger.
  ~Link();
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;
  void send(const wire::Envelope& env);
  // Waits up to timeout; false on timeout; throws UserError on a malformed frame.
  bool receive(wire::Envelope& env, std::chrono::milliseconds timeout);

 private:
  zmq::socket_t socket_;
  Codec codec_;
};

}  // namespace mpsfem::transport
