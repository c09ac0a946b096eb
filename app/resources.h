// The process's own use of the machine, as the morph report gives it per stage.
#pragma once

#include <cstdint>

namespace spheremorph::cli {

/// The peak resident memory of this process so far, in bytes (getrusage's ru_maxrss, which Linux
/// keeps as /proc/self/status's VmHWM), or -1 where the system does not say. It only grows.
/// Never throws.
std::int64_t peak_resident_bytes();

}  // namespace spheremorph::cli
