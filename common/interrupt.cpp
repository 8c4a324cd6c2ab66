#include "common/interrupt.hpp"

#include <csignal>
#include <string>

#include "common/error.hpp"

namespace mpsfem {

namespace {

volatile std::sig_atomic_t received = 0;

extern "C" void on_signal(int signal) {
  received = signal;
}

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupted() {
  return received != 0;
}

void throw_if_interrupted() {
  if (received != 0) throw UserError("interrupted by signal " + std::to_string(received));
}

}  // namespace mpsfem
