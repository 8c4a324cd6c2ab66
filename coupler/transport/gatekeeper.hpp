#pragma once
// The coupler's ZAP handler (ZeroMQ RFC 27): admits a CURVE client only when its public key is
// one of the run's, and names the holder (fluid, structure) as the connection's User-Id. A
// refused peer is logged with its address; the run is not disturbed, since ZeroMQ drops the
// connection at the handshake, before any message reaches the coupler. Connections that do not
// speak CURVE at all fail before ZAP is asked; a monitor on the guarded socket logs them with
// the address it read when it accepted them.
#include <atomic>
#include <deque>
#include <map>
#include <string>
#include <thread>
#include <zmq.hpp>

namespace mpsfem::transport {

class Gatekeeper {
 public:
  // admitted: Z85 public key -> the name its holder joins as. Call before `guarded` binds.
  Gatekeeper(zmq::context_t& context, zmq::socket_t& guarded,
             std::map<std::string, std::string> admitted);
  ~Gatekeeper();
  Gatekeeper(const Gatekeeper&) = delete;
  Gatekeeper& operator=(const Gatekeeper&) = delete;

 private:
  void serve();
  void answer_zap();
  void watch();  // the guarded socket's monitor: handshakes that fail before ZAP is asked
  void refused(const std::string& what);

  std::map<std::string, std::string> admitted_;
  zmq::socket_t zap_;
  zmq::socket_t monitor_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  long refusals_ = 0;
  std::map<int, std::string> addresses_;  // peer address of each connection accepted, by socket
  std::deque<std::string> failures_;      // handshakes failed, to be logged at their disconnection
};

}  // namespace mpsfem::transport
