#include "resources.h"

#include <sys/resource.h>

namespace spheremorph::cli {

std::int64_t peak_resident_bytes() {
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) != 0) return -1;
  return static_cast<std::int64_t>(usage.ru_maxrss) * 1024;  // Linux: kibibytes
}

}  // namespace spheremorph::cli
