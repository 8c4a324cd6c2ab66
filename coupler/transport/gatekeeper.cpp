#include "coupler/transport/gatekeeper.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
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

// The peer's address of a connected socket, "10.0.0.7:51234"; empty when it is gone.
std::string peer_address(int fd) {
  sockaddr_storage a{};
  socklen_t n = sizeof(a);
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &n) != 0) return {};
  if (a.ss_family != AF_INET && a.ss_family != AF_INET6) return "a local socket";
  char host[INET6_ADDRSTRLEN] = "";
  const void* ip = a.ss_family == AF_INET6
                       ? static_cast<const void*>(&reinterpret_cast<sockaddr_in6*>(&a)->sin6_addr)
                       : static_cast<const void*>(&reinterpret_cast<sockaddr_in*>(&a)->sin_addr);
  ::inet_ntop(a.ss_family, ip, host, sizeof host);
  const auto port = ntohs(a.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&a)->sin6_port
                                                  : reinterpret_cast<sockaddr_in*>(&a)->sin_port);
  return std::string(host) + ":" + std::to_string(port);
}

}  // namespace

Gatekeeper::Gatekeeper(zmq::context_t& context, zmq::socket_t& guarded,
                       std::map<std::string, std::string> admitted)
    : admitted_(std::move(admitted)),
      zap_(context, zmq::socket_type::rep),
      monitor_(context, zmq::socket_type::pair) {
  zap_.set(zmq::sockopt::linger, 0);
  zap_.bind(kZapEndpoint);
  if (zmq_socket_monitor(guarded.handle(), kMonitorEndpoint,
                         ZMQ_EVENT_ACCEPTED | ZMQ_EVENT_DISCONNECTED |
                             ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL |
                             ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL) != 0)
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
      if (items[1].revents & ZMQ_POLLIN) watch();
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

// An event is two frames: 2 bytes of event and 4 of value, then the endpoint. A connection
// that fails its handshake is accepted (value: its socket), fails (value: the protocol error)
// and is disconnected (value: its socket again): its address is taken while it is accepted and
// the refusal logged when it is disconnected.
void Gatekeeper::watch() {
  zmq::message_t event, endpoint;
  (void)monitor_.recv(event);
  if (event.more()) (void)monitor_.recv(endpoint);
  std::uint16_t id = 0;
  std::uint32_t value = 0;
  if (event.size() >= 6) {
    std::memcpy(&id, event.data(), 2);
    std::memcpy(&value, static_cast<const char*>(event.data()) + 2, 4);
  }
  const int fd = static_cast<int>(value);
  if (id == ZMQ_EVENT_ACCEPTED) {
    addresses_[fd] = peer_address(fd);
  } else if (id == ZMQ_EVENT_DISCONNECTED) {
    const auto it = addresses_.find(fd);
    const std::string address =
        it == addresses_.end() || it->second.empty() ? "an address no longer known" : it->second;
    if (it != addresses_.end()) addresses_.erase(it);
    if (failures_.empty()) return;  // a participant that leaves
    refused("a connection from " + address + " on " + text(endpoint) + ": " + failures_.front());
    failures_.pop_front();
  } else {
    // Without detail the peer hung up first: one that found the coupler speaks CURVE and it
    // does not, or no ZeroMQ peer at all (a port scan).
    failures_.push_back(
        id == ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL
            ? "it closed before the CURVE handshake ended (no key, or no ZeroMQ peer)"
        : value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH
            ? "it does not speak CURVE"
            : "its CURVE handshake does not hold (a wrong secret key, or replayed bytes)");
  }
}

}  // namespace mpsfem::transport
