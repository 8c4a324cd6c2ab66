#include "coupler/transport/link.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "coupler/transport/gatekeeper.hpp"
#include "coupler/transport/keys.hpp"

namespace mpsfem::transport {

const char* kind_name(wire::Envelope::BodyCase kind) {
  switch (kind) {
    case wire::Envelope::kHello:
      return "hello";
    case wire::Envelope::kWelcome:
      return "welcome";
    case wire::Envelope::kDtProposal:
      return "dt_proposal";
    case wire::Envelope::kDtDecision:
      return "dt_decision";
    case wire::Envelope::kState:
      return "state";
    case wire::Envelope::kLoad:
      return "load";
    case wire::Envelope::kHeartbeat:
      return "heartbeat";
    case wire::Envelope::kShutdown:
      return "shutdown";
    case wire::Envelope::kError:
      return "error";
    case wire::Envelope::kConvergence:
      return "convergence";
    case wire::Envelope::BODY_NOT_SET:
      break;
  }
  return "empty";
}

const char* role_name(wire::Role role) {
  switch (role) {
    case wire::FLUID:
      return "fluid";
    case wire::STRUCTURE:
      return "structure";
    default:
      return "unknown role";
  }
}

zmq::message_t Codec::encode(const wire::Envelope& env) {
  env.SerializeToString(&buffer_);
  return zmq::message_t(buffer_.data(), buffer_.size());
}

bool Codec::decode(const zmq::message_t& frame, wire::Envelope& env) {
  return frame.size() <= static_cast<size_t>(kMaxMessageBytes) &&
         env.ParseFromArray(frame.data(), static_cast<int>(frame.size()));
}

namespace {

// A signal that arrives during a send or a receive interrupts it (EINTR) before the frame has
// left or been taken: it is done again. What the signal asks for is acted on where the loops read
// its flag (common/interrupt.hpp); until this, a Ctrl-C landing inside a send made the coupler
// report a live peer as disconnected.
template <class Operation>
auto retrying_on_signal(Operation&& operation) {
  while (true) {
    try {
      return operation();
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
  }
}

// Waits for input; a signal (EINTR) counts as a timeout, so that the caller sees its flag.
bool readable(zmq::socket_t& socket, std::chrono::milliseconds timeout) {
  zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
  try {
    return zmq::poll(&item, 1, timeout) > 0;
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return false;
    throw;
  }
}

// Last messages (a stop, a goodbye) get this long to leave when a socket closes; a dead peer
// cannot hold an exit up for longer.
constexpr int kLingerMs = 1000;
constexpr int kLingerAfterSignalMs = 100;

// No limit on the messages queued for a peer (ZeroMQ's default is 1,000 a pipe, beyond which a
// send without waiting fails). The protocol is lockstep, so what queues up is heartbeats, sent
// while the peer works through a long step without reading; a queue full of them made the
// coupler's next decision fail to leave, and the run hang.
void unbounded_queues(zmq::socket_t& socket) {
  socket.set(zmq::sockopt::sndhwm, 0);
  socket.set(zmq::sockopt::rcvhwm, 0);
}

// libzmq replaces a stale ipc socket file silently, so a second coupler on the same path would
// steal the first one's participants; refuse when something still listens there.
void ensure_ipc_free(const std::string& endpoint) {
  const std::string path = endpoint.substr(6);
  sockaddr_un addr{};
  if (path.size() >= sizeof(addr.sun_path)) throw UserError("ipc path too long: " + endpoint);
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  const bool listening = ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  ::close(fd);
  if (listening) throw UserError("endpoint " + endpoint + " is already in use by another process");
}

// Anyone who can reach a tcp port could otherwise join as a participant and supply the loads.
void require_keys_for_tcp(const Address& address) {
  if (address.endpoint.rfind("tcp://", 0) == 0 && address.key_dir.empty())
    throw UserError("endpoint " + address.endpoint +
                    " is tcp: it needs the run's CURVE keys (--keys DIR or coupling.keys; "
                    "scripts/run makes them)");
}

}  // namespace

Hub::Hub(zmq::context_t& context, const Address& address, std::int64_t max_message_bytes)
    : socket_(context, zmq::socket_type::router) {
  const std::string& endpoint = address.endpoint;
  require_keys_for_tcp(address);
  socket_.set(zmq::sockopt::linger, kLingerMs);
  unbounded_queues(socket_);
  socket_.set(zmq::sockopt::maxmsgsize, std::min(max_message_bytes, kMaxMessageBytes));
  socket_.set(zmq::sockopt::router_mandatory, true);
  if (!address.key_dir.empty()) {
    const KeyPair own = read_key_pair(address.key_dir, "coupler");
    std::map<std::string, std::string> admitted;
    for (const char* holder : {"fluid", "structure"})
      admitted[read_public_key(address.key_dir, holder)] = holder;
    gatekeeper_ = std::make_unique<Gatekeeper>(context, socket_, std::move(admitted));
    socket_.set(zmq::sockopt::curve_server, true);
    socket_.set(zmq::sockopt::curve_secretkey, own.secret_key);
    socket_.set(zmq::sockopt::zap_domain, "mpsfem");
  }
  if (endpoint.rfind("ipc://", 0) == 0) ensure_ipc_free(endpoint);
  try {
    socket_.bind(endpoint);
  } catch (const zmq::error_t& e) {
    throw UserError("cannot bind " + endpoint + ": " + e.what());
  }
}

bool Hub::send(const std::string& peer, const wire::Envelope& env) {
  zmq::message_t body = codec_.encode(env);
  try {
    retrying_on_signal([&] {
      return socket_.send(zmq::buffer(peer), zmq::send_flags::sndmore | zmq::send_flags::dontwait);
    });
    retrying_on_signal([&] { return socket_.send(body, zmq::send_flags::dontwait); });
    return true;
  } catch (const zmq::error_t&) {
    return false;  // EHOSTUNREACH: the peer disconnected
  }
}

Hub::~Hub() = default;

bool Hub::receive(std::string& peer, wire::Envelope& env, bool& malformed,
                  std::chrono::milliseconds timeout) {
  if (!readable(socket_, timeout)) return false;
  zmq::message_t id, frame;
  retrying_on_signal([&] { return socket_.recv(id); });
  peer.assign(static_cast<const char*>(id.data()), id.size());
  malformed = !id.more();
  if (id.more()) {
    retrying_on_signal([&] { return socket_.recv(frame); });
    while (frame.more()) {  // drop extra frames: one envelope per message
      zmq::message_t extra;
      retrying_on_signal([&] { return socket_.recv(extra); });
      frame.swap(extra);
      malformed = true;
    }
    malformed = malformed || !Codec::decode(frame, env);
    // The holder the gatekeeper named for this connection's key; absent without CURVE.
    const char* holder = secure() ? zmq_msg_gets(frame.handle(), "User-Id") : nullptr;
    key_holder_ = holder != nullptr ? holder : "";
  }
  return true;
}

Link::Link(zmq::context_t& context, const Address& address, const std::string& holder)
    : socket_(context, zmq::socket_type::dealer) {
  const std::string& endpoint = address.endpoint;
  require_keys_for_tcp(address);
  socket_.set(zmq::sockopt::linger, kLingerMs);
  unbounded_queues(socket_);
  socket_.set(zmq::sockopt::maxmsgsize, kMaxMessageBytes);
  if (!address.key_dir.empty()) {
    const KeyPair own = read_key_pair(address.key_dir, holder);
    socket_.set(zmq::sockopt::curve_serverkey, read_public_key(address.key_dir, "coupler"));
    socket_.set(zmq::sockopt::curve_publickey, own.public_key);
    socket_.set(zmq::sockopt::curve_secretkey, own.secret_key);
  }
  try {
    socket_.connect(endpoint);
  } catch (const zmq::error_t& e) {
    throw UserError("cannot connect to " + endpoint + ": " + e.what());
  }
}

Link::~Link() {
  if (interrupted()) socket_.set(zmq::sockopt::linger, kLingerAfterSignalMs);
}

void Link::send(const wire::Envelope& env) {
  zmq::message_t frame = codec_.encode(env);
  retrying_on_signal([&] { return socket_.send(frame, zmq::send_flags::dontwait); });
}

bool Link::receive(wire::Envelope& env, std::chrono::milliseconds timeout) {
  if (!readable(socket_, timeout)) return false;
  zmq::message_t frame;
  retrying_on_signal([&] { return socket_.recv(frame); });
  if (frame.more() || !Codec::decode(frame, env))
    throw UserError("malformed message from the coupler");
  return true;
}

}  // namespace mpsfem::transport
