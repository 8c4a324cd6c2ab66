#include "coupler/transport/gatekeeper.hpp"

#include <zmq.h>

#include <cstdio>
#include <cstring>
#include <vector>

namespace mpsfem::transport {

namespace {

constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";  // fixed by RFC 27
constexpr const char* kMonitorEndpoint = "inproc://mpsfem-gatekeeper-monitor";
// A flood of strangers must not fill the log: the first refusals are named, the rest counted.
constexpr long kNamedRefusals = 20;

std::string text(const zmq::message_t& m) {
  return {static_cast<const char*>(m.data()), m.size()};
}

}  // namespace

Gatekeeper::Gatekeeper(zmq::context_t& context, zmq::socket_t& guarded,
                       std::map<std::string, std::string> admitted)
    : admitted_(std::move(admitted)),
      zap_(context, zmq::socket_type::rep),
      monitor_(context, zmq::socket_type::pair) {
  zap_.set(zmq::sockopt::linger, 0);
  zap_.bind(kZapEndpoint);
  if (zmq_socket_monitor(
          guarded.handle(), kMonitorEndpoint,
          ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL) != 0)
    throw zmq::error_t();
  monitor_.set(zmq::sockopt::linger, 0);
  monitor_.connect(kMonitorEndpoint);
  thread_ = std::thread([this] { serve(); });
}

Gatekeeper::~Gatekeeper() {
  stop_ = true;
  thread_.join();
  if (refusals_ > kNamedRefusals)
    std::fprintf(stderr, "coupler: %ld connections refused in all\n", refusals_);
}

void Gatekeeper::serve() {
  zmq::pollitem_t items[] = {{zap_.handle(), 0, ZMQ_POLLIN, 0},
                             {monitor_.handle(), 0, ZMQ_POLLIN, 0}};
  while (!stop_) {
    try {
      if (zmq::poll(items, 2, std::chrono::milliseconds(100)) <= 0) continue;
      if (items[0].revents & ZMQ_POLLIN) answer_zap();
      if (items[1].revents & ZMQ_POLLIN) report_handshake_failure();
    } catch (const zmq::error_t& e) {
      if (e.num() == ETERM) return;  // the context is closing
      if (e.num() != EINTR) std::fprintf(stderr, "coupler: gatekeeper: %s\n", e.what());
    }
  }
}

void Gatekeeper::refused(const std::string& what) {
  if (++refusals_ <= kNamedRefusals) std::fprintf(stderr, "coupler: refused %s\n", what.c_str());
}

// Request: version, request id, domain, address, routing id, mechanism, credentials...
// Reply: version, request id, status code, status text, user id, metadata.
void Gatekeeper::answer_zap() {
  std::vector<zmq::message_t> request;
  do {
    request.emplace_back();
    (void)zap_.recv(request.back());
  } while (request.back().more());
  std::string code = "400", status = "malformed ZAP request", user;
  if (request.size() >= 6 && text(request[0]) == "1.0") {
    const std::string address = text(request[3]), mechanism = text(request[5]);
    status = "not one of this run's keys";
    if (mechanism == "CURVE" && request.size() == 7 && request[6].size() == 32) {
      char z85[41];
      zmq_z85_encode(z85, static_cast<const std::uint8_t*>(request[6].data()), 32);
      if (const auto it = admitted_.find(z85); it != admitted_.end()) {
        code = "200";
        status = "OK";
        user = it->second;
      }
    } else {
      status = "mechanism " + mechanism + " is not CURVE";
    }
    if (code != "200") refused("a connection from " + address + ": " + status);
  }
  const std::string reply[] = {
      "1.0", request.size() > 1 ? text(request[1]) : "", code, status, user, ""};
  for (std::size_t i = 0; i < std::size(reply); ++i)
    zap_.send(zmq::buffer(reply[i]),
              i + 1 < std::size(reply) ? zmq::send_flags::sndmore : zmq::send_flags::none);
}

// An event is two frames: 2 bytes of event and 4 of value (here the protocol error), then the
// endpoint.
void Gatekeeper::report_handshake_failure() {
  zmq::message_t event, endpoint;
  (void)monitor_.recv(event);
  if (event.more()) (void)monitor_.recv(endpoint);
  std::uint16_t id = 0;
  std::uint32_t error = 0;
  if (event.size() >= 6) {
    std::memcpy(&id, event.data(), 2);
    std::memcpy(&error, static_cast<const char*>(event.data()) + 2, 4);
  }
  // Without detail the peer hung up first: one that found the coupler speaks CURVE and it does
  // not, or no ZeroMQ peer at all (a port scan).
  const char* why =
      id == ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL
          ? "it closed before the CURVE handshake ended (no key, or no ZeroMQ peer)"
      : error == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH
          ? "it does not speak CURVE"
          : "its CURVE handshake does not hold (a wrong secret key, or replayed bytes)";
  refused("a connection on " + text(endpoint) + ": " + why);
}

}  // namespace mpsfem::transport
