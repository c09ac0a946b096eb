// Numbers in the commands' human-readable lines.
#pragma once

#include <cstdio>
#include <string>

namespace spheremorph::cli {

/// x with `digits` decimals: fixed(0.31849, 3) = "0.318".
inline std::string fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

/// x with 4 significant digits: general(0.000123456) = "0.0001235".
inline std::string general(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace spheremorph::cli
