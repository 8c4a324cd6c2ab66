#pragma once
#include <cmath>

namespace mpsfem {

// The step to take when dt is allowed and time_left is to go. While more than a hundred steps
// are left it is dt itself, so that a run's steps do not depend on its end time (a run to 0.1 s
// passes through the states of the same run to 0.03 s up to its last hundred steps). Those share
// what is left equally, so that the run ends exactly at its end time without a short last step:
// the MPS source term of Eq. 8 scales with 1/dt^2, and a step even half as long as the one
// before jolts the pressure (the still tank's flip doubled when the last two steps took up the
// remainder); over a hundred steps each is at most 1% shorter than dt.
inline double fit_to_end(double dt, double time_left) {
  constexpr double kFitted = 100.0;
  if (!(dt < time_left)) return time_left;
  const double steps = std::ceil(time_left / dt - 1e-9);
  return steps > kFitted ? dt : time_left / steps;
}

}  // namespace mpsfem
