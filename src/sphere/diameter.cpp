// diameter.cpp: the farthest pair of a point set by extremes along direction sets and pruning.
//
// Method. Let (p, q) be a farthest pair, D = |q - p|, d = (q - p) / D, and let U be a set of unit
// directions, closed under negation, whose covering radius is α (every unit vector is within
// angle α of some u in U). For the u nearest to d, u·q - u·p = D cos∠(u, d) >= D cos α. Hence:
//   * the extremes along each u give pairs whose distance is at least the width
//     w(u) = max u·x - min u·x, so the best pair found, D0, satisfies D0 >= max_u w(u) >= D cos α;
//   * if D > D0, then p and q lie in the thin caps u·x < max(u) - D0 cos α (p) and
//     u·x > min(u) + D0 cos α (q) of some u with w(u) > D0 cos α. Only points in such caps can
//     belong to a pair longer than D0; all others are dropped.
// We run this with finer and finer direction sets (subdivided icosahedra, whose covering radius
// we compute exactly from their triangles) on the shrinking candidate set, improving D0 by double
// sweeps (farthest point from an end of the best pair) in between. Once few candidates are left,
// all their pairs are compared: the result is then exact (lower_bound_factor = 1). On point sets
// where the candidates do not shrink (points on a round sphere, where every point is nearly in a
// farthest pair) we stop when the work budget is spent and report the proven factor
// D0 cos α / max_u w(u) of the last stage (>= cos α).
//
// Cost: O(n k) for the first stage (k = 46 directions), then much less, but for round sets, which
// get one more pass with 181 directions; at 1M points about 0.1 s of CPU (0.2 s on a round sphere,
// which ends with factor cos(0.125) = 0.992). Deterministic: no threads, ties keep the first pair
// found.
#include "sphere/diameter.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <vector>

#include "spheremorph/core/errors.h"

namespace spheremorph::detail {
namespace {

struct DirectionSet {
  std::vector<Eigen::Vector3d> u;  // one of each antipodal pair; the set with negations covers
  double alpha = 0;                // covering radius of {±u} (radians), rounded up
};

// The vertices of the icosahedron with each face cut into m^2 triangles, projected to the unit
// sphere; the covering radius is the largest angular circumradius of those spherical triangles
// (a point of a spherical triangle is within its circumradius of one of its corners).
DirectionSet icosahedral_directions(int m) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  const std::vector<Eigen::Vector3d> ico = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                            {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                            {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  DirectionSet set;
  std::map<std::array<std::int64_t, 3>, int> seen;
  auto key = [](const Eigen::Vector3d& v) {
    return std::array<std::int64_t, 3>{std::llround(v.x() * 1e9), std::llround(v.y() * 1e9),
                                       std::llround(v.z() * 1e9)};
  };
  auto point = [&](int f, int i, int j) {  // barycentric (m - i - j, i, j) / m on face f
    const Eigen::Vector3d p =
        (ico[faces[f][0]] * (m - i - j) + ico[faces[f][1]] * i + ico[faces[f][2]] * j) / m;
    return Eigen::Vector3d(p.normalized());
  };
  double max_radius = 0;
  for (int f = 0; f < 20; ++f) {
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; i + j <= m; ++j) {
        const Eigen::Vector3d p = point(f, i, j);
        // Negation is exact, so -p of the antipodal face has exactly the key of -p.
        if (!seen.count(key(p)) && !seen.count(key(-p))) {
          seen[key(p)] = 1;
          set.u.push_back(p);
        }
        // The two small triangles with corner (i, j): (i,j),(i+1,j),(i,j+1) and
        // (i+1,j),(i+1,j+1),(i,j+1).
        for (int up = 0; up < 2; ++up) {
          if (i + j + 1 + up > m) continue;
          Eigen::Vector3d a, b, c;
          if (up == 0) {
            a = p, b = point(f, i + 1, j), c = point(f, i, j + 1);
          } else {
            a = point(f, i + 1, j), b = point(f, i + 1, j + 1), c = point(f, i, j + 1);
          }
          const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
          const double cos_r = std::min({n.dot(a), n.dot(b), n.dot(c)});
          max_radius = std::max(max_radius, std::acos(std::clamp(std::abs(cos_r), -1.0, 1.0)));
        }
      }
    }
  }
  set.alpha = max_radius + 1e-9;  // margin for the rounding of the computation above
  return set;
}

// The stages' direction sets, built once.
const std::vector<DirectionSet>& direction_levels() {
  static const std::vector<DirectionSet> levels = {
      icosahedral_directions(3), icosahedral_directions(6), icosahedral_directions(12),
      icosahedral_directions(24)};
  return levels;
}

struct Best {
  double d2 = -1;
  int i = 0, j = 0;
};

class Search {
 public:
  explicit Search(const Eigen::MatrixX3d& V) : V_(V) {}

  double sq(int a, int b) const { return (V_.row(a) - V_.row(b)).squaredNorm(); }

  void consider(int a, int b) {
    const double d2 = sq(a, b);
    if (d2 > best.d2) best = {d2, std::min(a, b), std::max(a, b)};
  }

  // The farthest candidate from a (first one on ties).
  int farthest(const std::vector<int>& C, int a) const {
    int far = a;
    double d2 = -1;
    for (int c : C) {
      const double e = sq(a, c);
      if (e > d2) d2 = e, far = c;
    }
    return far;
  }

  void brute_force(const std::vector<int>& C) {
    for (std::size_t s = 0; s < C.size(); ++s) {
      for (std::size_t t = s + 1; t < C.size(); ++t) consider(C[s], C[t]);
    }
  }

  Best best;

 private:
  const Eigen::MatrixX3d& V_;
};

// The extremes along each direction over the candidates (their coordinates X, Y, Z column by
// column), blocked so that the products vectorise.
struct Extremes {
  std::vector<double> lo, hi;
  std::vector<int> lo_at, hi_at;  // positions in the candidate list
};

constexpr int kBlock = 256;

Extremes extremes(const double* X, const double* Y, const double* Z, std::size_t n,
                  const std::vector<Eigen::Vector3d>& dirs) {
  const std::size_t k = dirs.size();
  Extremes e;
  e.lo.assign(k, std::numeric_limits<double>::infinity());
  e.hi.assign(k, -std::numeric_limits<double>::infinity());
  e.lo_at.assign(k, 0);
  e.hi_at.assign(k, 0);
  double buf[kBlock];
  for (std::size_t b = 0; b < n; b += kBlock) {
    const int len = static_cast<int>(std::min<std::size_t>(kBlock, n - b));
    const double *x = X + b, *y = Y + b, *z = Z + b;
    for (std::size_t d = 0; d < k; ++d) {
      const double ux = dirs[d].x(), uy = dirs[d].y(), uz = dirs[d].z();
      for (int t = 0; t < len; ++t) buf[t] = ux * x[t] + uy * y[t] + uz * z[t];
      // Four independent chains: the compiler does not vectorise a floating-point min/max.
      double lo4[4] = {buf[0], buf[0], buf[0], buf[0]}, hi4[4] = {buf[0], buf[0], buf[0], buf[0]};
      int t = 0;
      for (; t + 4 <= len; t += 4) {
        for (int r = 0; r < 4; ++r) {
          lo4[r] = buf[t + r] < lo4[r] ? buf[t + r] : lo4[r];
          hi4[r] = buf[t + r] > hi4[r] ? buf[t + r] : hi4[r];
        }
      }
      for (; t < len; ++t) {
        lo4[0] = buf[t] < lo4[0] ? buf[t] : lo4[0];
        hi4[0] = buf[t] > hi4[0] ? buf[t] : hi4[0];
      }
      const double lo = std::min({lo4[0], lo4[1], lo4[2], lo4[3]});
      const double hi = std::max({hi4[0], hi4[1], hi4[2], hi4[3]});
      if (lo < e.lo[d]) {
        int t = 0;
        while (buf[t] != lo) ++t;
        e.lo[d] = lo, e.lo_at[d] = static_cast<int>(b) + t;
      }
      if (hi > e.hi[d]) {
        int t = 0;
        while (buf[t] != hi) ++t;
        e.hi[d] = hi, e.hi_at[d] = static_cast<int>(b) + t;
      }
    }
  }
  return e;
}

// The positions s of the candidates that lie in a cap of a relevant direction d:
// u_d·x_s < hi_d - reach or u_d·x_s > lo_d + reach. Gives up (returns false) once more than
// `limit` are kept.
bool in_caps(const double* X, const double* Y, const double* Z, std::size_t n,
             const std::vector<Eigen::Vector3d>& dirs, const Extremes& e,
             const std::vector<std::size_t>& relevant, double reach, std::size_t limit,
             std::vector<int>& kept) {
  kept.clear();
  double buf[kBlock];
  unsigned char keep[kBlock];
  for (std::size_t b = 0; b < n; b += kBlock) {
    const int len = static_cast<int>(std::min<std::size_t>(kBlock, n - b));
    const double *x = X + b, *y = Y + b, *z = Z + b;
    std::fill(keep, keep + len, 0);
    for (std::size_t d : relevant) {
      const double ux = dirs[d].x(), uy = dirs[d].y(), uz = dirs[d].z();
      const double below = e.hi[d] - reach, above = e.lo[d] + reach;
      for (int t = 0; t < len; ++t) buf[t] = ux * x[t] + uy * y[t] + uz * z[t];
      for (int t = 0; t < len; ++t) keep[t] |= (buf[t] < below) | (buf[t] > above);
    }
    for (int t = 0; t < len; ++t) {
      if (keep[t]) kept.push_back(static_cast<int>(b) + t);
    }
    if (kept.size() > limit) return false;
  }
  return true;
}

constexpr std::size_t kBruteForce = 3000;  // candidates compared pairwise (4.5M pairs)
constexpr double kWorkBudget = 3e8;        // point-direction products over all stages

}  // namespace

Diameter mesh_diameter(const Eigen::MatrixX3d& V) {
  Diameter out;
  const Eigen::Index n = V.rows();
  if (!V.allFinite()) {
    throw Error(ErrorCode::InvalidArgument, "diameter: non-finite coordinate");
  }
  if (n < 2) return out;
  if (n > std::numeric_limits<int>::max()) {
    throw Error(ErrorCode::TooLarge, "diameter: " + std::to_string(n) + " points");
  }

  Search search(V);
  std::vector<int> C(static_cast<std::size_t>(n));
  std::iota(C.begin(), C.end(), 0);
  // A bound on the rounding of u·x and of D0 cos α (a few ulps of the largest |x|, taken
  // generously): the caps are widened by this much so that no candidate is lost.
  const double slack = 64 * std::numeric_limits<double>::epsilon() *
                       (std::sqrt(3.0) * V.cwiseAbs().maxCoeff() + 1e-300);

  const auto& levels = direction_levels();
  double work = 0;
  double factor = 0;  // the proven factor of the last stage run
  std::vector<double> gx, gy, gz;
  std::vector<int> kept;
  // One stage: extremes along level l over the candidates C, double sweeps, the factor; then,
  // when `filter`, C becomes the candidates in caps unless more than `limit` are (returns false).
  auto stage = [&](std::size_t l, bool filter, std::size_t limit) {
    const DirectionSet& level = levels[l];
    const std::size_t k = level.u.size();
    // The candidates' coordinates column by column (V's own columns while all are candidates).
    const double *X = V.col(0).data(), *Y = V.col(1).data(), *Z = V.col(2).data();
    if (C.size() < static_cast<std::size_t>(n)) {
      gx.resize(C.size()), gy.resize(C.size()), gz.resize(C.size());
      for (std::size_t s = 0; s < C.size(); ++s) {
        gx[s] = V(C[s], 0), gy[s] = V(C[s], 1), gz[s] = V(C[s], 2);
      }
      X = gx.data(), Y = gy.data(), Z = gz.data();
    }
    const Extremes e = extremes(X, Y, Z, C.size(), level.u);
    work += static_cast<double>(k * C.size());
    double max_width = 0;
    for (std::size_t d = 0; d < k; ++d) {
      search.consider(C[e.lo_at[d]], C[e.hi_at[d]]);
      max_width = std::max(max_width, e.hi[d] - e.lo[d]);
    }
    // Double sweeps from the best pair: cheap, and usually already exact.
    for (int sweep = 0; sweep < 4; ++sweep) {
      const double before = search.best.d2;
      const int a = search.best.i;
      const int b = search.farthest(C, a);
      search.consider(a, b);
      search.consider(b, search.farthest(C, b));
      if (search.best.d2 <= before) break;
    }
    const double D0 = std::sqrt(search.best.d2);
    const double cos_alpha = std::cos(level.alpha);
    // D <= max(D0, max_width / cos α) (see the top of this file); max_width <= D0.
    factor = max_width > 0 ? std::min(1.0, D0 * cos_alpha / (max_width + slack)) : 1.0;
    if (!filter) return true;

    // Keep the points in a cap of some direction wide enough to hold a longer pair.
    const double reach = D0 * cos_alpha - slack;
    std::vector<std::size_t> relevant;
    for (std::size_t d = 0; d < k; ++d) {
      if (e.hi[d] - e.lo[d] > reach) relevant.push_back(d);
    }
    const bool ok = in_caps(X, Y, Z, C.size(), level.u, e, relevant, reach, limit, kept);
    work += static_cast<double>(relevant.size() * C.size());
    if (!ok) return false;
    for (int& s : kept) s = C[static_cast<std::size_t>(s)];
    C.swap(kept);
    return true;
  };

  for (std::size_t l = 0; l < levels.size() && C.size() > kBruteForce; ++l) {
    if (l > 0 && work + static_cast<double>(levels[l].u.size() * C.size()) > kWorkBudget) break;
    // Keep at most what the next stage (or the brute force) can afford.
    std::size_t limit = kBruteForce;
    if (l + 1 < levels.size()) {
      const double left = kWorkBudget - work - static_cast<double>(levels[l].u.size() * C.size());
      limit =
          std::max(limit, static_cast<std::size_t>(std::max(0.0, left) /
                                                   static_cast<double>(levels[l + 1].u.size())));
    }
    if (!stage(l, true, limit)) {
      // The candidates do not shrink (a round point set): spend what is left of the budget on
      // the finest direction set it affords, for a better bound.
      for (std::size_t f = levels.size(); f-- > l + 1;) {
        if (work + static_cast<double>(levels[f].u.size() * C.size()) <= kWorkBudget) {
          stage(f, false, 0);
          break;
        }
      }
      break;
    }
  }

  if (C.size() <= kBruteForce) {
    search.brute_force(C);
    factor = 1;
  }
  out.pair = {search.best.i, search.best.j};
  out.length = std::sqrt(search.best.d2);
  out.lower_bound_factor = factor;
  return out;
}

}  // namespace spheremorph::detail
