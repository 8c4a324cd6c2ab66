// libFuzzer target: decoding of a wire frame as the coupler and the adapter do it, and the
// KFBI mapping a hostile hello's interface would build (bounded to small interfaces here, as
// the frame size bounds it in a real run).
#include <cstddef>
#include <cstdint>
#include <span>

#include "common/error.hpp"
#include "coupler/mapping/kfbi.hpp"
#include "coupler/transport/link.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  zmq::message_t frame(data, size);
  mpsfem::wire::Envelope env;
  if (!mpsfem::transport::Codec::decode(frame, env)) return 0;
  (void)mpsfem::transport::kind_name(env.body_case());
  if (!env.has_hello()) return 0;
  const auto& iface = env.hello().interface();
  if (iface.positions_size() > 512 || iface.positions_size() % 2 != 0) return 0;
  try {
    const std::span<const double> points(iface.positions().data(), iface.positions_size());
    mpsfem::mapping::Kfbi k(points, points, 2, iface.spacing());
    std::vector<double> out(points.size());
    k.nodes_to_particles(points, 2, out);
  } catch (const mpsfem::UserError&) {
  }
  return 0;
}
