// Strangers on the coupler's tcp endpoint (docs/protocol.md, "Security"). A run over tcp with
// the run's CURVE keys, attacked while it starts and while it steps: a client with no key, one
// with a key of its own, one that knows a participant's public key but not its secret, the
// structure's own key claiming the fluid's role, and a replay of the real fluid's recorded
// bytes. None of them joins, injects or stops anything: the run ends bit for bit as the same
// run without them, and the coupler names each refusal.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <zmq.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <zmq.hpp>

#include "coupler/transport/keys.hpp"
#include "coupler/transport/link.hpp"
#include "tests/support/coupled_run.hpp"
#include "tests/support/edited_case.hpp"
#include "tests/support/process.hpp"

namespace {

using mpsfem::testing::Process;
using mpsfem::testing::within;
namespace wire = mpsfem::wire;

const std::string kBin = MPSFEM_BIN_DIR;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

int connect_loopback(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0) return fd;
  ::close(fd);
  return -1;
}

// A byte-for-byte tcp relay on 127.0.0.1 to `port` that records what its one client sends: the
// wiretap an attacker on the network would have.
class Wiretap {
 public:
  explicit Wiretap(int port) : listener_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t n = sizeof(a);
    if (::bind(listener_, reinterpret_cast<sockaddr*>(&a), n) != 0 || ::listen(listener_, 1) != 0 ||
        ::getsockname(listener_, reinterpret_cast<sockaddr*>(&a), &n) != 0)
      throw std::runtime_error("wiretap: cannot listen");
    own_port_ = ntohs(a.sin_port);
    thread_ = std::thread([this, port] { relay(port); });
  }
  ~Wiretap() {
    stop_ = true;
    thread_.join();
    ::close(listener_);
  }
  int port() const { return own_port_; }
  std::string recorded() {
    std::lock_guard lock(mutex_);
    return recorded_;
  }

 private:
  void relay(int port) {
    pollfd wait{listener_, POLLIN, 0};
    while (!stop_ && ::poll(&wait, 1, 100) <= 0) {
    }
    if (stop_) return;
    const int client = ::accept(listener_, nullptr, nullptr);
    const int server = connect_loopback(port);
    if (server >= 0) {
      pollfd fds[] = {{client, POLLIN, 0}, {server, POLLIN, 0}};
      char buffer[1 << 16];
      while (!stop_) {
        if (::poll(fds, 2, 100) <= 0) continue;
        if (fds[0].revents & (POLLIN | POLLHUP)) {
          const ssize_t got = ::read(client, buffer, sizeof(buffer));
          if (got <= 0 || ::write(server, buffer, got) != got) break;
          std::lock_guard lock(mutex_);
          recorded_.append(buffer, got);
        }
        if (fds[1].revents & (POLLIN | POLLHUP)) {
          const ssize_t got = ::read(server, buffer, sizeof(buffer));
          if (got <= 0 || ::write(client, buffer, got) != got) break;
        }
      }
    }
    if (server >= 0) ::close(server);
    ::close(client);
  }
  int listener_, own_port_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::string recorded_;
};

wire::Envelope hello_as_fluid() {
  wire::Envelope env;
  env.set_protocol_version(mpsfem::transport::kProtocolVersion);
  env.mutable_hello()->set_role(wire::FLUID);
  env.mutable_hello()->set_solver_name("fluid_mps");
  return env;
}

// What a stranger would send once in: a load of 1 MPa on every point, then a stop.
void inject(zmq::socket_t& s) {
  wire::Envelope load, stop;
  load.set_protocol_version(mpsfem::transport::kProtocolVersion);
  load.mutable_load()->mutable_pressure()->Resize(173, 1e6);
  stop.set_protocol_version(mpsfem::transport::kProtocolVersion);
  stop.mutable_shutdown()->set_reason("stranger says stop");
  for (const auto* env : {&load, &stop}) {
    const std::string bytes = env->SerializeAsString();
    (void)s.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
  }
}

class Security : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/security_" + std::to_string(::getpid());
    std::filesystem::create_directories(dir_);
    mpsfem::transport::make_keys(dir_ + "/keys");
    // The held cylinder let go a centimetre above its floating level: it bobs, so that any
    // load that got in would show in its motion.
    case_.reset(new mpsfem::testing::EditedCase(mpsfem::testing::edited_case(
        std::string(MPSFEM_SOURCE_DIR) + "/tests/cases/standin_held.case", "bobbing",
        {{"end_time: 0.02", "end_time: 0.15"},
         {"fix_y: true", "fix_y: false"},
         {"center { x: 0 y: 0.3 }", "center { x: 0 y: 0.31 }"}})));
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) std::filesystem::remove_all(dir_, ignored);
  }
  std::unique_ptr<Process> start(const std::string& exe, const std::string& out, int port) {
    return std::make_unique<Process>(
        std::vector<std::string>{kBin + "/" + exe, "--case", case_->path, "--output", out,
                                 "--endpoint", "tcp://127.0.0.1:" + std::to_string(port), "--keys",
                                 dir_ + "/keys"},
        out + "/" + exe + ".log");
  }
  std::string dir_;
  std::unique_ptr<mpsfem::testing::EditedCase> case_;
};

TEST_F(Security, StrangersCannotJoinInjectOrStopARunOverTcp) {
  const int port = 21000 + ::getpid() % 20000;
  // The run alone.
  const std::string quiet = dir_ + "/quiet";
  std::filesystem::create_directories(quiet);
  {
    auto coupler = start("coupler", quiet, port);
    auto fluid = start("hydrostatic_fluid", quiet, port);
    auto structure = start("structure_rigid", quiet, port);
    ASSERT_EQ(coupler->wait(60), 0) << coupler->log();
    ASSERT_EQ(fluid->wait(10), 0) << fluid->log();
    ASSERT_EQ(structure->wait(10), 0) << structure->log();
    EXPECT_EQ(coupler->log().find("refused"), std::string::npos) << coupler->log();
  }
  // The same run, attacked. The strangers come first, before any participant.
  const std::string attacked = dir_ + "/attacked";
  std::filesystem::create_directories(attacked);
  auto coupler = start("coupler", attacked, port + 1);
  // Listening: a bare tcp connection gets through (and is logged as a failed handshake).
  ASSERT_TRUE(within(10.0, [&] {
    const int fd = connect_loopback(port + 1);
    if (fd >= 0) ::close(fd);
    return fd >= 0;
  }));
  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(port + 1);
  const std::string keys = dir_ + "/keys";
  zmq::context_t ctx(1);
  std::vector<zmq::socket_t> strangers;
  auto stranger = [&](auto&& configure) {
    strangers.emplace_back(ctx, zmq::socket_type::dealer);
    zmq::socket_t& s = strangers.back();
    s.set(zmq::sockopt::linger, 0);
    s.set(zmq::sockopt::reconnect_ivl, -1);  // one attempt each, so that the log can be counted
    configure(s);
    s.connect(endpoint);
    const std::string hello = hello_as_fluid().SerializeAsString();
    (void)s.send(zmq::buffer(hello), zmq::send_flags::dontwait);
  };
  char own_public[41], own_secret[41];
  ASSERT_EQ(zmq_curve_keypair(own_public, own_secret), 0);
  const std::string coupler_public = mpsfem::transport::read_public_key(keys, "coupler");
  stranger([](zmq::socket_t&) {});  // no key at all
  stranger([&](zmq::socket_t& s) {  // a key of its own
    s.set(zmq::sockopt::curve_serverkey, coupler_public);
    s.set(zmq::sockopt::curve_publickey, std::string(own_public));
    s.set(zmq::sockopt::curve_secretkey, std::string(own_secret));
  });
  stranger([&](zmq::socket_t& s) {  // the fluid's public key, not its secret
    s.set(zmq::sockopt::curve_serverkey, coupler_public);
    s.set(zmq::sockopt::curve_publickey, mpsfem::transport::read_public_key(keys, "fluid"));
    s.set(zmq::sockopt::curve_secretkey, std::string(own_secret));
  });
  stranger([&](zmq::socket_t& s) {  // the structure's whole pair, claiming the fluid's role
    const auto pair = mpsfem::transport::read_key_pair(keys, "structure");
    s.set(zmq::sockopt::curve_serverkey, coupler_public);
    s.set(zmq::sockopt::curve_publickey, pair.public_key);
    s.set(zmq::sockopt::curve_secretkey, pair.secret_key);
  });
  ASSERT_TRUE(within(10.0, [&] { return count(coupler->log(), "refused") >= 5; }))
      << coupler->log();
  // The real participants, the fluid through the attacker's wiretap.
  Wiretap tap(port + 1);
  auto fluid = start("hydrostatic_fluid", attacked, tap.port());
  auto structure = start("structure_rigid", attacked, port + 1);
  ASSERT_TRUE(within(10.0, [&] { return coupler->log().find(" joined on ") != std::string::npos; }))
      << coupler->log();
  // While the run steps: every stranger tries to inject a load and stop the run, and the
  // fluid's recorded handshake and hello are replayed on a connection of their own.
  for (auto& s : strangers) inject(s);
  const std::string recorded = tap.recorded();
  ASSERT_GT(recorded.size(), 300u);  // greeting, CURVE HELLO and INITIATE, the hello
  const int replay = connect_loopback(port + 1);
  ASSERT_GE(replay, 0);
  EXPECT_EQ(::write(replay, recorded.data(), recorded.size()), ssize_t(recorded.size()));
  EXPECT_EQ(coupler->wait(60), 0) << coupler->log();
  EXPECT_EQ(fluid->wait(10), 0) << fluid->log();
  EXPECT_EQ(structure->wait(10), 0) << structure->log();
  ::close(replay);

  const std::string log = coupler->log();
  EXPECT_EQ(count(log, "refused a connection from 127.0.0.1: not one of this run's keys"), 1u)
      << log;
  // The probe and the keyless client: whichever side of a keyless handshake gives up first.
  EXPECT_EQ(count(log, ": it does not speak CURVE") + count(log, ": it closed before the CURVE"),
            2u)
      << log;
  EXPECT_EQ(count(log, "its CURVE handshake does not hold"), 2u) << log;  // stolen, replayed
  // ZAP's refusal carries the peer's address always; the monitor reads the others' addresses
  // when it is told of their connection, and one that hangs up at once (the probe, the keyless
  // client, the replay) may be gone by then: logged as "an address no longer known".
  EXPECT_EQ(count(log, "refused a connection from "), 5u) << log;
  EXPECT_EQ(count(log, "the structure key cannot join as the fluid"), 1u) << log;
  const std::string alone = slurp(quiet + "/structure_series.csv");
  EXPECT_GT(count(alone, "\n"), 100u);
  EXPECT_EQ(slurp(attacked + "/structure_series.csv"), alone);
  // The coupler's series ends with its wall seconds (mapping, step); the rest agrees bit for bit.
  const auto physics = [](const std::string& text) {
    std::string out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      out += line.substr(0, line.rfind(',', line.rfind(',') - 1)) + "\n";
    return out;
  };
  EXPECT_EQ(physics(slurp(attacked + "/coupler_series.csv")),
            physics(slurp(quiet + "/coupler_series.csv")));
}

}  // namespace
