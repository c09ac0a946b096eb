// Fuzz target: the exact predicates (core/predicates.h). Points are decoded from the input as
// raw doubles, small integers (exact degeneracies are common among them), or combinations of
// earlier points that are exactly collinear or coplanar, and every predicate is checked against
// its exact-only evaluation and against the symmetries of the determinant it is the sign of:
// - orient3d, orient2d, orient_sphere equal their _exact variants;
// - orient3d is antisymmetric in its four points (a swap of any two flips the sign) and invariant
//   under even permutations; orient_sphere(a, b, c) = orient3d(a, b, c, 0) and is invariant under
//   cyclic shifts; orient2d likewise in its three points;
// - collinear(a, b, c) holds exactly when the three 2D projections of a, b, c are collinear;
// - same_ray(p, q) implies orient_sphere(p, q, r) = 0 for every r;
// - orient_sphere_sos is never 0 for distinct ids, agrees with orient_sphere where that is not 0,
//   and is antisymmetric under a swap of two (point, id) pairs.
// A violation aborts (a finding); a non-finite coordinate may only give Error(InvalidArgument).
#include <array>
#include <cstdint>
#include <cstdlib>

#include "fuzz_input.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"

namespace {

using spheremorph::Point3;

void require(bool ok) {
  if (!ok) std::abort();
}

double coordinate(spheremorph::fuzz::Bytes& in) {
  switch (in.below(4)) {
    case 0:
      return in.raw_double();
    case 1:  // small integers: exact ties
      return static_cast<double>(static_cast<int>(in.byte()) - 128);
    case 2:  // small integers times a power of two: exact, at any magnitude
      return std::ldexp(static_cast<double>(static_cast<int>(in.byte()) - 128),
                        static_cast<int>(in.byte()) - 128);
    default:  // near a small integer: the filters' hard cases
      return static_cast<double>(static_cast<int>(in.byte()) - 128) +
             std::ldexp(static_cast<double>(in.byte()), -60);
  }
}

Point3 point(spheremorph::fuzz::Bytes& in, const std::array<Point3, 4>& earlier, int count) {
  if (count >= 2 && in.below(3) == 0) {
    // On the line through two earlier points, at a dyadic parameter: often exactly collinear.
    const Point3& a = earlier[in.below(static_cast<unsigned>(count))];
    const Point3& b = earlier[in.below(static_cast<unsigned>(count))];
    const double s = std::ldexp(static_cast<double>(static_cast<int>(in.byte()) - 128), -4);
    return {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])};
  }
  return {coordinate(in), coordinate(in), coordinate(in)};
}

bool finite(const Point3& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

void check(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  using namespace spheremorph;
  const int s = orient3d(a, b, c, d);
  require(s == orient3d_exact(a, b, c, d));
  require(orient3d(b, a, c, d) == -s);
  require(orient3d(a, b, d, c) == -s);
  require(orient3d(d, b, c, a) == -s);
  require(orient3d(b, c, a, d) == s);
  require(orient3d(c, d, a, b) == s);

  const int t = orient_sphere(a, b, c);
  require(t == orient_sphere_exact(a, b, c));
  require(t == orient3d(a, b, c, Point3{0, 0, 0}));
  require(orient_sphere(b, c, a) == t);
  require(orient_sphere(b, a, c) == -t);

  const int u = orient2d(a[0], a[1], b[0], b[1], c[0], c[1]);
  require(u == orient2d_exact(a[0], a[1], b[0], b[1], c[0], c[1]));
  require(orient2d(b[0], b[1], c[0], c[1], a[0], a[1]) == u);
  require(orient2d(b[0], b[1], a[0], a[1], c[0], c[1]) == -u);

  const bool flat = orient2d(a[0], a[1], b[0], b[1], c[0], c[1]) == 0 &&
                    orient2d(a[1], a[2], b[1], b[2], c[1], c[2]) == 0 &&
                    orient2d(a[2], a[0], b[2], b[0], c[2], c[0]) == 0;
  require(collinear(a, b, c) == flat);

  if (same_ray(a, b)) require(orient_sphere(a, b, c) == 0 && orient_sphere(a, b, d) == 0);

  const int p = orient_sphere_sos(a, 0, b, 1, c, 2);
  require(p != 0);
  if (t != 0) require(p == t);
  require(orient_sphere_sos(b, 1, a, 0, c, 2) == -p);
  require(orient_sphere_sos(b, 1, c, 2, a, 0) == p);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  spheremorph::fuzz::Bytes in(data, size);
  std::array<Point3, 4> p{};
  for (int k = 0; k < 4; ++k) p[static_cast<std::size_t>(k)] = point(in, p, k);
  const bool all_finite = finite(p[0]) && finite(p[1]) && finite(p[2]) && finite(p[3]);
  try {
    check(p[0], p[1], p[2], p[3]);
  } catch (const spheremorph::Error& e) {
    // Only a coordinate that is not finite may be refused, and only as InvalidArgument: finite
    // doubles of any magnitude are exact rationals, which the exact stage always decides.
    require(!all_finite && e.code() == spheremorph::ErrorCode::InvalidArgument);
  }
  return 0;
}
