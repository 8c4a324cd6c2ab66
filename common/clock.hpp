#pragma once
// Wall-clock seconds for the run profiles each process prints when it finishes.
#include <chrono>

namespace mpsfem {

inline double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace mpsfem
