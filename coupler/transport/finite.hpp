#pragma once
// Every number a participant sends must be finite: a NaN or an infinity passed on would surface
// in the other solver as a failure of its own (a body that "left the tank"), blaming the wrong
// process.
#include <google/protobuf/message.h>

#include <string>

namespace mpsfem::transport {

// The first non-finite floating-point value in `message` and its nested messages, as
// "state.displacement[12] = nan"; empty when all are finite (a dt proposal's dt_max may be +inf:
// no limit).
std::string first_non_finite(const google::protobuf::Message& message);

}  // namespace mpsfem::transport
