// shapes.h: generated inputs that the tests and bench_prepare share: a UV sphere's soup, many
// copies of one position, and the long polygons (slit circle, star, comb) that once made
// validation, repair and ear clipping quadratic.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "spheremorph/core/soup.h"

namespace spheremorph::test {

using Points = std::vector<std::array<double, 3>>;

/// A UV sphere of radius 1 with `around` vertices per ring and around / 2 - 1 rings, as a soup.
inline PolygonSoup uv_sphere(int around) {
  const int rings = around / 2;
  PolygonSoup s;
  s.positions.push_back({0, 0, 1});
  for (int i = 1; i < rings; ++i) {
    for (int j = 0; j < around; ++j) {
      const double t = std::numbers::pi * i / rings, p = 2 * std::numbers::pi * j / around;
      s.positions.push_back({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
    }
  }
  s.positions.push_back({0, 0, -1});
  const auto id = [&](int i, int j) { return 1 + (i - 1) * around + j % around; };
  const int south = static_cast<int>(s.positions.size()) - 1;
  for (int j = 0; j < around; ++j) {
    const std::int32_t f[3] = {0, id(1, j), id(1, j + 1)};
    s.add_face(f, 3);
    const std::int32_t g[3] = {south, id(rings - 1, j + 1), id(rings - 1, j)};
    s.add_face(g, 3);
  }
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < around; ++j) {
      const std::int32_t f[3] = {id(i, j), id(i + 1, j), id(i + 1, j + 1)};
      const std::int32_t g[3] = {id(i, j), id(i + 1, j + 1), id(i, j + 1)};
      s.add_face(f, 3);
      s.add_face(g, 3);
    }
  }
  return s;
}

/// `n` triangles fanned around the unit circle, each with its own copy of the apex (0, 0, 0.5):
/// n copies of one position (the near-duplicate pass once tested every pair of them).
inline PolygonSoup apex_copies(int n) {
  PolygonSoup s;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    s.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int i = 0; i < n; ++i) {
    const std::int32_t f[3] = {static_cast<std::int32_t>(s.positions.size()), i, (i + 1) % n};
    s.positions.push_back({0, 0, 0.5});
    s.add_face(f, 3);
  }
  return s;
}

/// Polygons of n corners in the plane z = 0, counter-clockwise. A circle whose last two corners
/// form a narrow slit towards the centre (only the slit's corners see every side):
inline Points slit_circle(int n) {
  Points p;
  for (int i = 0; i < n - 2; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.5) / (n - 2);
    p.push_back({std::cos(a), std::sin(a), 0});
  }
  p.push_back({0.05, 0.0005, 0});
  p.push_back({0.05, -0.0005, 0});
  return p;
}
/// a star of alternate radii 1 and 0.3 (no fan):
inline Points star(int n) {
  Points p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n, r = i % 2 ? 0.3 : 1.0;
    p.push_back({r * std::cos(a), r * std::sin(a), 0});
  }
  return p;
}
/// a comb of (n - 2) / 4 teeth (no fan):
inline Points comb(int n) {
  const int teeth = (n - 2) / 4;
  Points p = {{0, 0, 0}, {2.0 * teeth, 0, 0}};
  for (int j = teeth - 1; j >= 0; --j) {
    p.push_back({2.0 * j + 2, 1, 0});
    p.push_back({2.0 * j + 2, 10, 0});
    p.push_back({2.0 * j + 1, 10, 0});
    p.push_back({2.0 * j + 1, 1, 0});
  }
  return p;
}

/// The soup of one polygon over all of `points`, in order.
inline PolygonSoup one_polygon(const Points& points) {
  PolygonSoup s;
  s.positions = points;
  std::vector<std::int32_t> corners(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) corners[i] = static_cast<std::int32_t>(i);
  s.add_face(corners.data(), static_cast<std::int64_t>(corners.size()));
  return s;
}

}  // namespace spheremorph::test
