// region_colours.cpp: region_colours of features.h.
#include <cmath>
#include <cstdint>

#include "spheremorph/features/features.h"

namespace spheremorph {

Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3> region_colours(const Eigen::VectorXi& region) {
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3> c(region.size(), 3);
  for (Eigen::Index v = 0; v < region.size(); ++v) {
    const int r = region[v];
    if (r == 0) {
      c.row(v) << 200, 200, 200;
      continue;
    }
    const double h = std::fmod(r * 137.508, 360.0) / 60.0;  // hue sector, saturation 0.75
    const double x = 1 - std::fabs(std::fmod(h, 2.0) - 1);
    double rgb[3] = {0, 0, 0};
    const int sector = static_cast<int>(h);
    const int big[6] = {0, 1, 1, 2, 2, 0}, small[6] = {1, 0, 2, 1, 0, 2};
    rgb[big[sector]] = 1;
    rgb[small[sector]] = x;
    for (int k = 0; k < 3; ++k) {
      c(v, k) = static_cast<std::uint8_t>(std::lround(255 * (0.25 + 0.75 * rgb[k])));
    }
  }
  return c;
}

}  // namespace spheremorph
