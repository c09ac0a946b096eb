// weld.cpp: merging the vertices of prepare()'s working soup, at exactly equal positions (the
// lossless "weld" fix) and, when asked, closer than a distance (the opt-in "weld_epsilon" repair,
// --weld EPS). See weld.h.
#include "prepare/weld.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/numeric.h"
#include "prepare/soup_edit.h"
#include "prepare/soup_topology.h"

namespace spheremorph::detail {

namespace {

using Point = std::array<double, 3>;

// ---- weld within a distance -----------------------------------------------------------------
//
// Vertices closer than eps are merged, transitively, each class into its smallest id. "Closer"
// is the test weld_close() (the squared distance, scaled by a power of two so that it neither
// overflows nor underflows, below eps squared), so the result is exactly the closure of that
// test over all pairs, for every finite eps > 0 and every finite coordinates.
//
// Grid. With H the smallest power of two >= eps, coarse cells have side H and fine cells side
// h = H / 4 (< eps / 2), both aligned at the origin. Because h is a power of two, a cell number
// floor(x / h) is computed exactly (a scaling by 2^-k and a floor), whatever eps is: no rounding
// puts a point in the wrong cell, and tiny or subnormal eps needs no special case. A coordinate
// whose cell number would reach 2^62 (eps tiny against it) is "far": its neighbouring doubles are
// more than 128 eps apart, so only an exactly equal coordinate can be within eps of it; a far
// coordinate is keyed by its own value, and only that key is searched on that axis. So cell
// numbers never overflow, and a huge eps (larger than the whole mesh) just gives a handful of
// cells: everything then merges through the rules below in O(n).
//
// Work. (1) A fine cell has diameter sqrt(3) h < 0.87 eps, so its vertices are all within eps of
// each other: they are united at once, without a test. (2) Two points within eps lie in the same
// or neighbouring coarse cells (coordinates differ by less than H), so each coarse cell is
// compared with itself and its 26 neighbours (one of each pair), fine cell against fine cell:
// a fine pair already in one class is skipped; one whose bounding boxes are at least eps apart is
// skipped; one whose boxes are entirely within eps is united; only the others compare their
// points, stopping at the first pair within eps. The box tests use the same rounded operations
// in the same order as weld_close(), so they agree with it exactly.
//
// Bound. Hashing and sorting the cells is O(n) expected (O(n log n) in a cell sort when one coarse
// cell holds most vertices). A fine cell meets the fine cells of 27 coarse cells, at most 64 in
// each, so there are at most 27 * 64 = 1728 box tests per fine cell, hence per vertex: O(n), and
// about 14 hash look-ups and box tests per vertex on a mesh whose edges are longer than eps. The
// one super-linear term is the point comparison of two fine cells whose boxes straddle eps and
// whose vertices are not joined yet: it costs |A| |B| only when no pair of them is within eps
// although their boxes come within eps, i.e. two dense clusters that face each other at almost
// exactly eps (the exact decision for such a pair, bichromatic closest pair, has no linear-time
// algorithm in 3D). Every other comparison either ends with a union (at most n - 1 of them) or is
// bounded by the vertices of neighbouring fine cells.

// A vertex's cell, at one of the two levels: per axis a cell number, or for a far coordinate its
// bits (flagged in `far`).
struct WeldCell {
  std::int64_t c[3];
  std::uint8_t far;
  bool operator==(const WeldCell& o) const {
    return c[0] == o.c[0] && c[1] == o.c[1] && c[2] == o.c[2] && far == o.far;
  }
};

std::uint64_t hash_cell(const WeldCell& cell) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull ^ cell.far;
  for (const std::int64_t x : cell.c) {
    h = (h ^ static_cast<std::uint64_t>(x)) * 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
  }
  return h;
}

// Numbers the distinct coarse cells in order of first appearance (open addressing).
class CellIndex {
 public:
  explicit CellIndex(std::size_t expected) {
    std::size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    slots_.assign(capacity, -1);
    mask_ = capacity - 1;
  }
  // The number of `cell`, adding it when new.
  std::int32_t insert(const WeldCell& cell) {
    std::size_t i = hash_cell(cell) & mask_;
    for (; slots_[i] >= 0; i = (i + 1) & mask_) {
      if (cells_[slots_[i]] == cell) return slots_[i];
    }
    slots_[i] = static_cast<std::int32_t>(cells_.size());
    cells_.push_back(cell);
    return slots_[i];
  }
  // The number of `cell`, or -1.
  std::int32_t find(const WeldCell& cell) const {
    for (std::size_t i = hash_cell(cell) & mask_; slots_[i] >= 0; i = (i + 1) & mask_) {
      if (cells_[slots_[i]] == cell) return slots_[i];
    }
    return -1;
  }
  const WeldCell& cell(std::int32_t id) const { return cells_[id]; }
  std::int32_t size() const { return static_cast<std::int32_t>(cells_.size()); }

 private:
  std::vector<std::int32_t> slots_;
  std::vector<WeldCell> cells_;
  std::size_t mask_ = 0;
};

// The exponent e of H = 2^e, the smallest power of two >= eps (eps finite and > 0).
int weld_exponent(double eps) {
  int e = 0;
  const double m = std::frexp(eps, &e);  // eps = m 2^e, 0.5 <= m < 1
  return m == 0.5 ? e - 1 : e;
}

// The squared distance of a and b and eps squared, both scaled by 2^(-2 e), compared.
bool close_scaled(const Point& a, const Point& b, double eps_scaled, int e) {
  const double d0 = std::ldexp(a[0] - b[0], -e);
  const double d1 = std::ldexp(a[1] - b[1], -e);
  const double d2 = std::ldexp(a[2] - b[2], -e);
  return d0 * d0 + d1 * d1 + d2 * d2 < eps_scaled * eps_scaled;
}

// A fine cell: its vertices order[begin, end) and their bounding box.
struct FineCell {
  std::int32_t begin, end;
  Point lo, hi;
};

// The squared gap and span of two boxes, scaled like close_scaled and summed in its order: each
// rounded step is monotone, so gap2 <= the scaled squared distance of every pair of their points
// <= span2, exactly as close_scaled computes it.
void box_distances(const FineCell& a, const FineCell& b, int e, double& gap2, double& span2) {
  gap2 = 0;
  span2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({0.0, b.lo[k] - a.hi[k], a.lo[k] - b.hi[k]});
    const double span = std::max(b.hi[k] - a.lo[k], a.hi[k] - b.lo[k]);
    const double g = std::ldexp(gap, -e);
    const double s = std::ldexp(span, -e);
    gap2 += g * g;
    span2 += s * s;
  }
}

}  // namespace

bool weld_close(const Point& a, const Point& b, double eps) {
  const int e = weld_exponent(eps);
  return close_scaled(a, b, std::ldexp(eps, -e), e);
}

std::vector<std::int32_t> weld_classes(const std::vector<Point>& positions,
                                       const std::vector<std::uint8_t>& eligible, double eps) {
  const auto nv = static_cast<std::int32_t>(positions.size());
  DisjointSets<Id> sets(nv);
  const int e = weld_exponent(eps);
  const double eps_scaled = std::ldexp(eps, -e);
  const int k = e - 2;  // fine cells of side 2^k
  constexpr double kFar = 0x1p62;

  // Fine cell numbers (or far bits) per eligible vertex, and the coarse cells.
  std::vector<std::int32_t> members;
  for (std::int32_t v = 0; v < nv; ++v) {
    if (eligible[v]) members.push_back(v);
  }
  std::vector<WeldCell> fine(members.size());
  std::vector<std::int32_t> coarse(members.size());
  CellIndex index(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    const Point& p = positions[members[i]];
    WeldCell f{{0, 0, 0}, 0};
    WeldCell c{{0, 0, 0}, 0};
    for (int a = 0; a < 3; ++a) {
      const double t = std::ldexp(p[a], -k);  // exact unless it overflows or underflows
      if (!(std::fabs(t) < kFar)) {
        std::int64_t bits = 0;
        std::memcpy(&bits, &p[a], sizeof bits);
        f.c[a] = c.c[a] = bits;
        f.far |= static_cast<std::uint8_t>(1 << a);
        c.far = f.far;
        continue;
      }
      auto cell = static_cast<std::int64_t>(std::floor(t));
      if (cell == 0 && p[a] < 0) cell = -1;  // a negative coordinate that underflowed to -0
      f.c[a] = cell;
      c.c[a] = cell >> 2;  // floor(cell / 4): an arithmetic shift
    }
    fine[i] = f;
    coarse[i] = index.insert(c);
  }

  // Vertices by coarse cell (counting sort), then by fine cell within it (by vertex id within a
  // fine cell), and the fine cells of each coarse cell.
  const std::int32_t cells = index.size();
  std::vector<std::int32_t> start(static_cast<std::size_t>(cells) + 1, 0);
  for (const std::int32_t c : coarse) ++start[c + 1];
  for (std::int32_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<std::int32_t> order(members.size());  // positions in `members`
  {
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < members.size(); ++i) {
      order[fill[coarse[i]]++] = static_cast<std::int32_t>(i);
    }
  }
  const auto fine_less = [&fine](std::int32_t x, std::int32_t y) {
    const WeldCell& a = fine[x];
    const WeldCell& b = fine[y];
    for (int i = 0; i < 3; ++i) {
      if (a.c[i] != b.c[i]) return a.c[i] < b.c[i];
    }
    return x < y;
  };
  std::vector<FineCell> fines;
  std::vector<std::int32_t> fine_start(static_cast<std::size_t>(cells) + 1, 0);
  for (std::int32_t c = 0; c < cells; ++c) {
    std::sort(order.begin() + start[c], order.begin() + start[c + 1], fine_less);
    fine_start[c] = static_cast<std::int32_t>(fines.size());
    for (std::int32_t i = start[c]; i < start[c + 1]; ++i) {
      const Point& p = positions[members[order[i]]];
      if (i == start[c] || !(fine[order[i]] == fine[order[i - 1]])) {
        fines.push_back(FineCell{i, i + 1, p, p});
        continue;
      }
      FineCell& cell = fines.back();
      cell.end = i + 1;
      for (int a = 0; a < 3; ++a) {
        cell.lo[a] = std::min(cell.lo[a], p[a]);
        cell.hi[a] = std::max(cell.hi[a], p[a]);
      }
      sets.unite(members[order[cell.begin]], members[order[i]]);  // (1): within one fine cell
    }
  }
  fine_start[cells] = static_cast<std::int32_t>(fines.size());

  // (2): fine cells of neighbouring coarse cells.
  const auto compare = [&](const FineCell& a, const FineCell& b) {
    const std::int32_t ra = members[order[a.begin]];
    const std::int32_t rb = members[order[b.begin]];
    if (sets.find(ra) == sets.find(rb)) return;
    double gap2 = 0, span2 = 0;
    box_distances(a, b, e, gap2, span2);
    const double limit = eps_scaled * eps_scaled;
    if (!(gap2 < limit)) return;
    if (span2 < limit) {
      sets.unite(ra, rb);
      return;
    }
    for (std::int32_t i = a.begin; i < a.end; ++i) {
      const Point& p = positions[members[order[i]]];
      for (std::int32_t j = b.begin; j < b.end; ++j) {
        if (close_scaled(p, positions[members[order[j]]], eps_scaled, e)) {
          sets.unite(ra, rb);
          return;
        }
      }
    }
  };
  for (std::int32_t c = 0; c < cells; ++c) {
    const WeldCell& here = index.cell(c);
    for (int m = 0; m < 27; ++m) {
      const int offset[3] = {m % 3 - 1, m / 3 % 3 - 1, m / 9 - 1};
      WeldCell there = here;
      bool valid = true;
      for (int a = 0; a < 3 && valid; ++a) {
        if (here.far & (1 << a)) {
          valid = offset[a] == 0;  // a far coordinate: only its own value is within eps
        } else {
          there.c[a] += offset[a];
        }
      }
      const std::int32_t d = valid ? index.find(there) : -1;
      if (d < c) continue;  // absent, or the pair was handled from d
      for (std::int32_t x = fine_start[c]; x < fine_start[c + 1]; ++x) {
        for (std::int32_t y = d == c ? x + 1 : fine_start[d]; y < fine_start[d + 1]; ++y) {
          compare(fines[x], fines[y]);
        }
      }
    }
  }
  return std::move(sets).take_roots();
}

// Merges referenced, finite vertices closer than eps (weld_classes). Returns the number of
// vertices merged away.
std::int64_t weld_within(PolygonSoup& s, double eps) {
  std::vector<std::uint8_t> eligible = referenced(s);
  for (std::size_t v = 0; v < eligible.size(); ++v) {
    eligible[v] = eligible[v] && finite(s.positions[v]);
  }
  const std::vector<std::int32_t> rep = weld_classes(s.positions, eligible, eps);
  std::int64_t merged = 0;
  for (std::size_t v = 0; v < rep.size(); ++v) merged += rep[v] != static_cast<std::int32_t>(v);
  if (merged) renumber_vertices(s, rep);
  return merged;
}

// ---- weld exactly equal positions -----------------------------------------------------------

std::vector<std::int32_t> exact_classes(const PolygonSoup& s) {
  const auto nv = static_cast<std::int32_t>(s.positions.size());
  const std::vector<std::uint8_t> used = referenced(s);
  std::vector<std::int32_t> order;
  order.reserve(s.positions.size());
  for (std::int32_t v = 0; v < nv; ++v) {
    const Point& p = s.positions[v];
    if (used[v] && !std::isnan(p[0]) && !std::isnan(p[1]) && !std::isnan(p[2])) order.push_back(v);
  }
  const auto& P = s.positions;
  std::sort(order.begin(), order.end(), [&P](std::int32_t a, std::int32_t b) {
    for (int k = 0; k < 3; ++k) {
      if (P[a][k] != P[b][k]) return P[a][k] < P[b][k];  // == treats -0.0 as 0.0
    }
    return a < b;
  });
  std::vector<std::int32_t> rep(static_cast<std::size_t>(nv));
  for (std::int32_t v = 0; v < nv; ++v) rep[v] = v;
  for (std::size_t i = 1; i < order.size(); ++i) {
    const Point& a = P[order[i - 1]];
    const Point& b = P[order[i]];
    if (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) rep[order[i]] = rep[order[i - 1]];
  }
  return rep;
}

}  // namespace spheremorph::detail
