#pragma once
/// @file run_watch.hpp
/// @brief Extremes over a run, for stability checks: the fastest and most accelerated target
/// particle, the time steps, the most particles ever outside the container.
#include <algorithm>

namespace crater {

struct RunWatch {
  double max_speed_target = 0.0;  ///< over moving target particles [m/s]
  double max_accel_target = 0.0;  ///< [m/s^2]
  double dt_min = 1e30, dt_max = 0.0;
  long escaped_max = 0;            ///< most target particles outside the container at a record
};

}  // namespace crater
