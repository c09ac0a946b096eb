// image.cpp: side_by_side and count_foreground of render.h.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "spheremorph/core/errors.h"
#include "spheremorph/render/render.h"

namespace spheremorph {

Image side_by_side(const std::vector<Image>& panels) {
  if (panels.empty()) throw Error(ErrorCode::InvalidArgument, "side_by_side: no panels");
  const int w = panels.front().width, h = panels.front().height;
  for (const Image& p : panels) {
    if (p.width != w || p.height != h ||
        p.rgb.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3)
      throw Error(ErrorCode::InvalidArgument, "side_by_side: panels of different sizes");
  }
  Image out{w * static_cast<int>(panels.size()), h, {}};
  out.rgb.resize(static_cast<std::size_t>(out.width) * h * 3);
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    for (int y = 0; y < h; ++y) {
      std::copy_n(panels[k].rgb.data() + static_cast<std::size_t>(y) * row, row,
                  out.rgb.data() + static_cast<std::size_t>(y) * out.width * 3 + k * row);
    }
  }
  return out;
}

std::int64_t count_foreground(const Image& image, const Eigen::Vector3f& background,
                              int tolerance) {
  int bg[3];
  for (int c = 0; c < 3; ++c) bg[c] = static_cast<int>(std::lround(255.0f * background(c)));
  std::int64_t count = 0;
  for (std::size_t i = 0; i + 2 < image.rgb.size(); i += 3) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(static_cast<int>(image.rgb[i + c]) - bg[c]) > tolerance) {
        ++count;
        break;
      }
    }
  }
  return count;
}

}  // namespace spheremorph
