#pragma once
// One exception type for everything a user can cause (bad input, a failed peer, a diverged run):
// the executable prints its one-line message and exits non-zero.
#include <stdexcept>
#include <string>

namespace mpsfem {

struct UserError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace mpsfem
