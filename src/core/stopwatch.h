// stopwatch.h: the one way the library times its stages (the seconds its reports carry).
#pragma once

#include <chrono>

namespace spheremorph::detail {

using Clock = std::chrono::steady_clock;

/// Seconds from t0 until now.
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace spheremorph::detail
