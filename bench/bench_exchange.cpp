// Cost of one coupling exchange over ZeroMQ: a state message out and a load message back,
// between two sockets of this process, for 100 to 10,000 interface values: over ipc without
// keys, and over ipc and tcp with CURVE (authenticated and encrypted, as every tcp link is).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <thread>

#include "coupler/transport/keys.hpp"
#include "coupler/transport/link.hpp"

namespace {

using namespace mpsfem;

void round_trip(benchmark::State& state, const Address& address) {
  const int values = static_cast<int>(state.range(0));
  if (!address.key_dir.empty()) transport::make_keys(address.key_dir);
  zmq::context_t ctx(1);
  transport::Hub hub(ctx, address);
  transport::Link link(ctx, address, "fluid");
  wire::Envelope state_msg, load_msg, got;
  state_msg.set_protocol_version(transport::kProtocolVersion);
  state_msg.mutable_state()->mutable_displacement()->Resize(values, 1e-3);
  state_msg.mutable_state()->mutable_velocity()->Resize(values, 2.0);
  load_msg.set_protocol_version(transport::kProtocolVersion);
  load_msg.mutable_load()->mutable_pressure()->Resize(values / 2, 1000.0);
  // Handshake so that the hub knows the link's identity.
  link.send(load_msg);
  std::string peer;
  bool malformed = false;
  hub.receive(peer, got, malformed, std::chrono::milliseconds(2000));
  for (auto _ : state) {
    hub.send(peer, state_msg);
    link.receive(got, std::chrono::milliseconds(2000));
    link.send(load_msg);
    hub.receive(peer, got, malformed, std::chrono::milliseconds(2000));
  }
  state.SetItemsProcessed(state.iterations() * values);
}

const std::string kScratch = "/tmp/mpsfem-bench-" + std::to_string(::getpid());

void BM_ExchangeIpc(benchmark::State& state) {
  round_trip(state, {"ipc://" + kScratch + ".sock"});
}
void BM_ExchangeIpcCurve(benchmark::State& state) {
  round_trip(state, {"ipc://" + kScratch + "-curve.sock", kScratch + "-keys"});
}
void BM_ExchangeTcpCurve(benchmark::State& state) {
  round_trip(state, {"tcp://127.0.0.1:47311", kScratch + "-keys"});
}

BENCHMARK(BM_ExchangeIpc)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExchangeIpcCurve)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExchangeTcpCurve)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
