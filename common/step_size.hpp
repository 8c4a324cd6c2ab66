#pragma once
#include <cmath>

namespace mpsfem {

// The largest step no longer than dt that divides the time left into equal steps, so that a run
// ends exactly at its end time without a sliver of a last step (the MPS source term of Eq. 8
// scales with 1/dt^2 and turns a tiny step into a pressure spike).
inline double fit_to_end(double dt, double time_left) {
  if (!(dt < time_left)) return time_left;
  return time_left / std::ceil(time_left / dt - 1e-9);
}

}  // namespace mpsfem
