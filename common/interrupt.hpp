#pragma once
// SIGINT and SIGTERM end a run the orderly way: the handler only raises a flag, and the loops
// that wait or step check it and unwind with a UserError, so that every output is flushed and
// closed and the peers are told.
namespace mpsfem {

void install_interrupt_handlers();
bool interrupted();
// Throws UserError("interrupted by signal N") once a signal has arrived.
void throw_if_interrupted();

}  // namespace mpsfem
