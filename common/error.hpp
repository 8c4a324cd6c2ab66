#pragma once
// One exception type for everything a user can cause (bad input, a failed peer, a diverged run):
// the executable prints its one-line message and exits non-zero.
#include <stdexcept>
#include <string>

namespace mpsfem {

struct UserError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A path as a message shows it: one longer than 100 characters keeps its first and last 40, so
// that the line stays readable (an output folder can be 4,000 characters deep).
inline std::string shortened(const std::string& path) {
  return path.size() <= 100 ? path : path.substr(0, 40) + "..." + path.substr(path.size() - 40);
}

}  // namespace mpsfem
