#pragma once
// Where a coupling link goes and with which keys. A key folder (coupler/transport/keys.hpp)
// makes the link CURVE-authenticated and encrypted; a tcp endpoint needs one, an ipc endpoint
// (a socket in a private folder) may go without.
#include <string>

namespace mpsfem {

namespace config {
class Coupling;
}
struct CommandLine;

struct Address {
  std::string endpoint;   // ipc://PATH or tcp://HOST:PORT
  std::string key_dir{};  // empty: no CURVE
};

// The run's address: --endpoint and --keys over the case's coupling.endpoint and coupling.keys.
Address coupling_address(const CommandLine& cl, const config::Coupling& coupling);

}  // namespace mpsfem
