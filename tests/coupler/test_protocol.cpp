// The wire protocol: every message survives a round trip, and the coupler answers each kind of
// bad input with one clear error instead of a crash or a hang.
#include <gtest/gtest.h>
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "coupler/transport/link.hpp"
#include "tests/support/process.hpp"

namespace {

using namespace mpsfem;
using mpsfem::testing::Process;

const std::string kBin = MPSFEM_BIN_DIR;
const std::string kCase = std::string(MPSFEM_SOURCE_DIR) + "/tests/cases/standin_long.case";

wire::Envelope roundtrip(const wire::Envelope& in) {
  transport::Codec codec;
  const zmq::message_t frame = codec.encode(in);
  wire::Envelope out;
  EXPECT_TRUE(transport::Codec::decode(frame, out));
  return out;
}

TEST(Protocol, EveryMessageRoundTrips) {
  std::vector<wire::Envelope> all(9);
  for (auto& e : all) e.set_protocol_version(transport::kProtocolVersion);
  auto* h = all[0].mutable_hello();
  h->set_role(wire::STRUCTURE);
  h->set_solver_name("s");
  h->mutable_interface()->set_dimension(2);
  h->mutable_interface()->add_positions(0.5);
  h->mutable_interface()->add_connectivity(3);
  all[1].mutable_welcome()->set_end_time(0.2);
  all[2].mutable_dt_proposal()->set_dt_max(1e-4);
  all[3].mutable_dt_decision()->set_subcycles(14);
  all[4].mutable_state()->add_displacement(-1e-3);
  all[5].mutable_load()->add_pressure(2943.0);
  all[6].mutable_heartbeat();
  all[7].mutable_shutdown()->set_reason("done");
  all[8].mutable_error()->set_code(wire::Error::BAD_LENGTH);
  for (const auto& e : all) {
    const wire::Envelope back = roundtrip(e);
    EXPECT_EQ(back.SerializeAsString(), e.SerializeAsString());
    EXPECT_EQ(back.body_case(), e.body_case());
  }
}

TEST(Protocol, GarbageFrameIsNotAnEnvelope) {
  const std::string junk = "\xff\xff\xff\xff\x0f not a protobuf";
  wire::Envelope out;
  EXPECT_FALSE(transport::Codec::decode(zmq::message_t(junk.data(), junk.size()), out));
}

// A signal can land inside a send or a receive (ZeroMQ then fails it with EINTR); Ctrl-C and
// scripts/run's SIGTERM do so at any moment. Every frame still arrives, each once: under a storm
// of signals (a handler that returns, SIGUSR1, one every few microseconds) 2,000 frames each way
// between a Hub and a Link, in lockstep, and none is left over. Before the transport retried
// such a call, 1 to 4 of the 2,000 round trips failed in each of four runs here (one send in
// fifty with no pause between the signals), and the coupler took such a failure for a peer that
// had gone (run_script_stops_cleanly_on_sigterm failed once that way).
extern "C" void ignore_signal(int) {}

TEST(Protocol, SignalsDuringSendsAndReceivesLoseNoFrame) {
  struct sigaction action {};
  action.sa_handler = ignore_signal;
  sigemptyset(&action.sa_mask);
  struct sigaction previous {};
  ASSERT_EQ(sigaction(SIGUSR1, &action, &previous), 0);
  const std::string dir = ::testing::TempDir() + "/signals_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  zmq::context_t context;
  transport::Hub hub(context, {"ipc://" + dir + "/s.sock"});
  transport::Link link(context, {"ipc://" + dir + "/s.sock"}, "fluid");
  wire::Envelope env;
  env.set_protocol_version(transport::kProtocolVersion);
  env.mutable_heartbeat();
  link.send(env);  // the hub learns the link's identity from its first frame
  std::string peer;
  bool malformed = false;
  wire::Envelope in;
  while (!hub.receive(peer, in, malformed, std::chrono::milliseconds(100))) {
  }
  std::atomic<bool> done{false};
  const pthread_t target = pthread_self();
  std::thread storm([&] {
    while (!done) {
      pthread_kill(target, SIGUSR1);
      std::this_thread::sleep_for(std::chrono::microseconds(5));
    }
  });
  // In lockstep, as the protocol goes: each frame is waited for (up to 2 s; a wait that a
  // signal cuts short counts as a timeout) before the next is sent.
  const auto arrives = [](auto&& receive) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < deadline)
      if (receive()) return true;
    return false;
  };
  constexpr int kFrames = 2000;
  int sent = 0, to_link = 0, to_hub = 0, thrown = 0;
  for (int i = 0; i < kFrames; ++i) {
    try {
      sent += hub.send(peer, env);
      to_link += arrives([&] { return link.receive(in, std::chrono::milliseconds(10)); });
      link.send(env);
      to_hub += arrives([&] {
        return hub.receive(peer, in, malformed, std::chrono::milliseconds(10)) && !malformed;
      });
    } catch (const std::exception&) {  // ZeroMQ's EINTR, or a frame read half
      ++thrown;
    }
  }
  done = true;
  storm.join();
  sigaction(SIGUSR1, &previous, nullptr);
  EXPECT_FALSE(link.receive(in, std::chrono::milliseconds(50))) << "a frame arrived twice";
  EXPECT_FALSE(hub.receive(peer, in, malformed, std::chrono::milliseconds(50)))
      << "a frame arrived twice";
  EXPECT_EQ(thrown, 0);
  EXPECT_EQ(sent, kFrames);
  EXPECT_EQ(to_link, kFrames);
  EXPECT_EQ(to_hub, kFrames);
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
}

// A coupler process on a private endpoint, and raw links that play its participants.
class CouplerUnderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/protocol_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
    endpoint_ = "ipc://" + dir_ + "/c.sock";
    coupler_ = std::make_unique<Process>(
        std::vector<std::string>{kBin + "/coupler", "--case", case_file(), "--output", dir_,
                                 "--endpoint", endpoint_},
        dir_ + "/coupler.log");
    // Wait for the bind, so that the order in which raw links say hello is the order sent.
    for (int i = 0; i < 500 && !std::filesystem::exists(dir_ + "/c.sock"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  void TearDown() override {
    coupler_.reset();
    std::error_code ignored;
    if (!HasFailure()) std::filesystem::remove_all(dir_, ignored);
  }
  wire::Envelope hello(wire::Role role, unsigned version = transport::kProtocolVersion) {
    wire::Envelope e;
    e.set_protocol_version(version);
    e.mutable_hello()->set_role(role);
    e.mutable_hello()->set_solver_name("raw");
    auto* i = e.mutable_hello()->mutable_interface();
    i->set_dimension(2);
    i->set_spacing(0.002);
    for (double x : {0.0, 0.001}) {  // two points, close enough to map onto each other
      i->add_positions(x);
      i->add_positions(0.0);
      i->add_normals(0.0);
      i->add_normals(1.0);
      i->add_areas(0.001);
    }
    return e;
  }
  // Both raw participants say hello and are welcomed.
  void join(transport::Link& fluid, transport::Link& structure) {
    fluid.send(hello(wire::FLUID));
    structure.send(hello(wire::STRUCTURE));
    ASSERT_TRUE(next(fluid).has_welcome());
    ASSERT_TRUE(next(structure).has_welcome());
  }
  // Both join, propose a step and are told the coupler's decision: the first step is under way.
  void join_and_decide(transport::Link& fluid, transport::Link& structure) {
    ASSERT_NO_FATAL_FAILURE(join(fluid, structure));
    const wire::Envelope p = proposal(1e-4);
    fluid.send(p);
    structure.send(p);
    ASSERT_TRUE(next(fluid).has_dt_decision());
    ASSERT_TRUE(next(structure).has_dt_decision());
  }
  static wire::Envelope proposal(double dt_max) {
    wire::Envelope e;
    e.set_protocol_version(transport::kProtocolVersion);
    e.mutable_dt_proposal()->set_dt_max(dt_max);
    return e;
  }
  // Next message that is not a heartbeat, within 5 s.
  wire::Envelope next(transport::Link& link) {
    wire::Envelope e;
    for (int i = 0; i < 500; ++i) {
      if (link.receive(e, std::chrono::milliseconds(10)) && !e.has_heartbeat()) return e;
    }
    ADD_FAILURE() << "no answer from the coupler";
    return e;
  }
  virtual std::string case_file() { return kCase; }
  std::string dir_, endpoint_;
  zmq::context_t ctx_{1};
  std::unique_ptr<Process> coupler_;
};

// The stand-in case with a heartbeat every 0.1 ms and no silence timeout to speak of.
class CouplerWithFastHeartbeats : public CouplerUnderTest {
 protected:
  std::string case_file() override {
    std::ifstream in(kCase);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "coupling { max_dt: 0.001 }";
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos);
    text.replace(at, from.size(),
                 "coupling { max_dt: 0.001 heartbeat_interval: 0.0001 participant_timeout: 60 }");
    const std::string path = dir_ + "/fast_heartbeats.case";
    std::ofstream(path) << text;
    return path;
  }
};

TEST_F(CouplerUnderTest, WrongProtocolVersionIsRefused) {
  transport::Link link(ctx_, {endpoint_}, "fluid");
  link.send(hello(wire::FLUID, 99));
  const wire::Envelope e = next(link);
  ASSERT_TRUE(e.has_error());
  EXPECT_EQ(e.error().code(), wire::Error::PROTOCOL_VERSION);
  EXPECT_NE(e.error().message().find("version 99"), std::string::npos) << e.error().message();
}

// A participant of protocol version 1 (before the implicit scheme's messages) is told that the
// coupler speaks 2.
TEST_F(CouplerUnderTest, VersionOneParticipantIsToldBothVersions) {
  ASSERT_EQ(transport::kProtocolVersion, 2u);
  transport::Link link(ctx_, {endpoint_}, "fluid");
  link.send(hello(wire::STRUCTURE, 1));
  const wire::Envelope e = next(link);
  ASSERT_TRUE(e.has_error());
  EXPECT_EQ(e.error().code(), wire::Error::PROTOCOL_VERSION);
  EXPECT_NE(e.error().message().find("speaks protocol version 1, the coupler speaks 2"),
            std::string::npos)
      << e.error().message();
}

TEST_F(CouplerUnderTest, SecondParticipantWithTheSameRoleIsRefused) {
  transport::Link first(ctx_, {endpoint_}, "fluid"), second(ctx_, {endpoint_}, "fluid");
  first.send(hello(wire::FLUID));
  // The coupler sends heartbeats to joined participants only: the first one has joined.
  wire::Envelope beat;
  bool joined = false;
  for (int i = 0; i < 500 && !joined; ++i)
    joined = first.receive(beat, std::chrono::milliseconds(10)) && beat.has_heartbeat();
  ASSERT_TRUE(joined);
  second.send(hello(wire::FLUID));
  const wire::Envelope e = next(second);
  ASSERT_TRUE(e.has_error());
  EXPECT_EQ(e.error().code(), wire::Error::DUPLICATE_ROLE);
}

TEST_F(CouplerUnderTest, MessageOfTheWrongTypeStopsTheRunNamingTheSender) {
  transport::Link fluid(ctx_, {endpoint_}, "fluid"), structure(ctx_, {endpoint_}, "structure");
  ASSERT_NO_FATAL_FAILURE(join(fluid, structure));
  wire::Envelope wrong;
  wrong.set_protocol_version(transport::kProtocolVersion);
  wrong.mutable_state()->add_displacement(0.0);
  fluid.send(wrong);  // a state where a dt proposal is due
  const wire::Envelope e = next(structure);
  ASSERT_TRUE(e.has_error());
  EXPECT_NE(e.error().message().find(
                "fluid participant (raw) sent state where the protocol expects dt_proposal"),
            std::string::npos)
      << e.error().message();
  EXPECT_EQ(coupler_->wait(5), 1);
}

TEST_F(CouplerUnderTest, ArrayOfTheWrongLengthStopsTheRun) {
  transport::Link fluid(ctx_, {endpoint_}, "fluid"), structure(ctx_, {endpoint_}, "structure");
  ASSERT_NO_FATAL_FAILURE(join_and_decide(fluid, structure));
  wire::Envelope s;
  s.set_protocol_version(transport::kProtocolVersion);
  s.mutable_state()->add_displacement(0.0);  // 1 value for 2 nodes in 2D
  s.mutable_state()->add_velocity(0.0);
  structure.send(s);
  const wire::Envelope e = next(fluid);
  ASSERT_TRUE(e.has_error());
  EXPECT_NE(e.error().message().find("structure sent a state of 1 values for 2 nodes"),
            std::string::npos)
      << e.error().message();
  EXPECT_EQ(coupler_->wait(5), 1);
}

// A structure whose state carries a NaN (a diverged solver, a bug in a participant of another
// language) is stopped at the coupler, named, before the fluid sees the value: the fluid is
// told why, and the verdict blames the structure.
TEST_F(CouplerUnderTest, NonFiniteValueStopsTheRunNamingTheSender) {
  transport::Link fluid(ctx_, {endpoint_}, "fluid"), structure(ctx_, {endpoint_}, "structure");
  ASSERT_NO_FATAL_FAILURE(join_and_decide(fluid, structure));
  wire::Envelope s;
  s.set_protocol_version(transport::kProtocolVersion);
  for (double v : {0.0, 0.0, 0.0, std::nan("")}) s.mutable_state()->add_displacement(v);
  for (int k = 0; k < 4; ++k) s.mutable_state()->add_velocity(0.0);
  structure.send(s);
  const wire::Envelope e = next(fluid);
  ASSERT_TRUE(e.has_error());
  const std::string why =
      "structure participant (raw) sent a value that is not finite: state.displacement[3] = nan";
  EXPECT_NE(e.error().message().find(why), std::string::npos) << e.error().message();
  EXPECT_EQ(coupler_->wait(5), 1);
  std::ifstream verdict(dir_ + "/coupler_verdict.txt");
  const std::string text((std::istreambuf_iterator<char>(verdict)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("failed: raw\nrole: structure\n"), std::string::npos) << text;
}

TEST_F(CouplerUnderTest, HelloWithANonFiniteValueIsRefused) {
  transport::Link link(ctx_, {endpoint_}, "fluid");
  wire::Envelope h = hello(wire::FLUID);
  h.mutable_hello()->mutable_interface()->set_areas(1, INFINITY);
  link.send(h);
  const wire::Envelope e = next(link);
  ASSERT_TRUE(e.has_error());
  EXPECT_NE(e.error().message().find("participant raw sent a value that is not finite: "
                                     "hello.interface.areas[1] = inf"),
            std::string::npos)
      << e.error().message();
}

TEST_F(CouplerUnderTest, EndpointAlreadyInUseIsRefused) {
  // SetUp waited for the first coupler's socket: it is bound.
  Process second(
      {kBin + "/coupler", "--case", kCase, "--output", dir_ + "/2", "--endpoint", endpoint_},
      dir_ + "/coupler2.log");
  EXPECT_EQ(second.wait(5), 1);
  EXPECT_NE(second.log().find("already in use"), std::string::npos) << second.log();
}

// A participant busy for a long step reads nothing, while the coupler, waiting on the other one,
// sends it a heartbeat every interval; they queue (ZeroMQ's pipes, the socket's buffer). Here
// up to 30,000 of them in 3 s (0.2 s apart by default, that is 100 minutes' worth): the decision
// that follows them still arrives. With ZeroMQ's default limit of 1,000 queued messages a pipe, the
// coupler's send of it failed silently once the queue was full, and both sides then waited
// for each other, heartbeats flowing, forever.
TEST_F(CouplerWithFastHeartbeats, DecisionReachesAParticipantThatReadNothingForSeconds) {
  transport::Link fluid(ctx_, {endpoint_}, "fluid"), structure(ctx_, {endpoint_}, "structure");
  ASSERT_NO_FATAL_FAILURE(join(fluid, structure));
  const wire::Envelope p = proposal(1e-4);
  fluid.send(p);
  std::this_thread::sleep_for(std::chrono::seconds(3));  // neither reads meanwhile
  structure.send(p);
  for (transport::Link* link : {&fluid, &structure}) {
    wire::Envelope e;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline &&
           !(link->receive(e, std::chrono::milliseconds(10)) && !e.has_heartbeat())) {
    }
    EXPECT_TRUE(e.has_dt_decision()) << "no decision after the heartbeats";
  }
}

// A coupler still waiting for its participants (standin_long keeps the default 30 s connect
// timeout; the timeout itself is tested in test_executables) stops at once on SIGTERM, saying why.
TEST_F(CouplerUnderTest, WaitingCouplerStopsOnSigterm) {
  EXPECT_EQ(coupler_->wait(0.3), -1);
  coupler_->kill(SIGTERM);
  EXPECT_EQ(coupler_->wait(5), 1);
  EXPECT_EQ(coupler_->log(), "coupler: error: interrupted by signal 15\n");
}

}  // namespace
