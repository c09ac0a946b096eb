// self_intersections.cpp: the intersecting face pairs of a mesh (self_intersections.h): a
// bounding volume hierarchy over the faces' boxes proposes the candidate pairs, the exact decision
// of face_pair.h settles each.
//
// The boxes are the exact minima and maxima of the corners' coordinates and are compared closed
// (<=), so two faces that meet, even at one point, always have overlapping boxes: the hierarchy
// only removes pairs, never decides one. The tree is built by median splits of the box centres
// along the longest axis of their extent (ties by face id), which keeps it balanced whatever the
// slivers look like, and every face then walks it with its own box, keeping the partners g > f.
// The faces are taken in fixed blocks whose results are combined in block order, and each face's
// partners are sorted, so the count and the sample are the same for any number of threads.
#include "spheremorph/morph/self_intersections.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "core/blocked.h"
#include "core/points.h"
#include "morph/face_pair.h"
#include "spheremorph/core/errors.h"

namespace spheremorph {
namespace {

constexpr std::int32_t kLeafSize = 4;
// Faces per partial result. A block's faces cost a few microseconds each, so blocks of this size
// amortise the parallel region; the size decides nothing in the result (counts and sorted ids).
constexpr std::int64_t kBlock = 1 << 13;
// Deeper than any tree of median splits over int32 faces (at most 31 levels) needs.
constexpr std::size_t kStackSize = 96;

struct Box {
  std::array<double, 3> lo{}, hi{};
};

bool overlap(const Box& a, const Box& b) {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] &&
         a.lo[2] <= b.hi[2] && b.lo[2] <= a.hi[2];
}

void include(Box& a, const Box& b) {
  for (int i = 0; i < 3; ++i) {
    a.lo[i] = std::min(a.lo[i], b.lo[i]);
    a.hi[i] = std::max(a.hi[i], b.hi[i]);
  }
}

detail::FaceCorners corners_of(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P,
                               Eigen::Index f) {
  return {detail::point_of(P, F(f, 0)), detail::point_of(P, F(f, 1)), detail::point_of(P, F(f, 2))};
}

Box box_of(const detail::FaceCorners& c) {
  Box b{c[0], c[0]};
  for (int k = 1; k < 3; ++k) include(b, Box{c[k], c[k]});
  return b;
}

/// The hierarchy: node 0 is the root; a node with count > 0 is a leaf over
/// faces[first, first + count), otherwise its children are the nodes first and first + 1.
class FaceTree {
 public:
  explicit FaceTree(const std::vector<Box>& boxes) : boxes_(boxes), faces_(boxes.size()) {
    std::iota(faces_.begin(), faces_.end(), std::int32_t{0});
    if (faces_.empty()) return;
    nodes_.push_back({});
    struct Task {
      std::int32_t node, begin, end;
    };
    std::vector<Task> todo{{0, 0, static_cast<std::int32_t>(faces_.size())}};
    while (!todo.empty()) {
      const Task t = todo.back();
      todo.pop_back();
      Box box = boxes_[static_cast<std::size_t>(faces_[static_cast<std::size_t>(t.begin)])];
      Box centres{};
      centres.lo = centres.hi = centre(faces_[static_cast<std::size_t>(t.begin)]);
      for (std::int32_t i = t.begin + 1; i < t.end; ++i) {
        const std::int32_t f = faces_[static_cast<std::size_t>(i)];
        include(box, boxes_[static_cast<std::size_t>(f)]);
        const auto c = centre(f);
        include(centres, Box{c, c});
      }
      nodes_[static_cast<std::size_t>(t.node)].box = box;
      if (t.end - t.begin <= kLeafSize) {
        nodes_[static_cast<std::size_t>(t.node)].first = t.begin;
        nodes_[static_cast<std::size_t>(t.node)].count = t.end - t.begin;
        continue;
      }
      int axis = 0;
      for (int k = 1; k < 3; ++k) {
        if (centres.hi[k] - centres.lo[k] > centres.hi[axis] - centres.lo[axis]) axis = k;
      }
      const std::int32_t mid = t.begin + (t.end - t.begin) / 2;
      std::nth_element(faces_.begin() + t.begin, faces_.begin() + mid, faces_.begin() + t.end,
                       [&](std::int32_t f, std::int32_t g) {
                         const double cf = centre(f)[axis], cg = centre(g)[axis];
                         return cf < cg || (cf == cg && f < g);
                       });
      const auto child = static_cast<std::int32_t>(nodes_.size());
      nodes_[static_cast<std::size_t>(t.node)].first = child;
      nodes_.push_back({});
      nodes_.push_back({});
      todo.push_back({child, t.begin, mid});
      todo.push_back({child + 1, mid, t.end});
    }
  }

  /// Calls visit(g) for every face g whose box overlaps `box`.
  template <class Visit>
  void query(const Box& box, const Visit& visit) const {
    if (nodes_.empty()) return;
    std::array<std::int32_t, kStackSize> stack{};
    std::size_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
      if (!overlap(n.box, box)) continue;
      if (n.count > 0) {
        for (std::int32_t i = n.first; i < n.first + n.count; ++i) {
          const std::int32_t g = faces_[static_cast<std::size_t>(i)];
          if (overlap(boxes_[static_cast<std::size_t>(g)], box)) visit(g);
        }
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
  }

 private:
  struct Node {
    Box box;
    std::int32_t first = 0, count = 0;
  };
  // Twice the box centre; only its order matters.
  std::array<double, 3> centre(std::int32_t f) const {
    const Box& b = boxes_[static_cast<std::size_t>(f)];
    return {b.lo[0] + b.hi[0], b.lo[1] + b.hi[1], b.lo[2] + b.hi[2]};
  }
  const std::vector<Box>& boxes_;
  std::vector<std::int32_t> faces_;
  std::vector<Node> nodes_;
};

/// The pairs found in one block of faces.
struct Found {
  std::int64_t pairs = 0;
  std::vector<std::array<std::int32_t, 2>> sample;
  void add(const Found& later) {
    for (const auto& pair : later.sample) {
      if (sample.size() >= SelfIntersections::kSampleSize) break;
      sample.push_back(pair);
    }
    pairs += later.pairs;
  }
};

void check_face(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P, Eigen::Index f) {
  for (int k = 0; k < 3; ++k) {
    const std::int32_t v = F(f, k);
    if (v < 0 || v >= P.rows()) {
      throw Error(ErrorCode::InvalidArgument,
                  "self_intersections: face " + std::to_string(f) + " has vertex index " +
                      std::to_string(v) + ", outside [0, " + std::to_string(P.rows()) + ")");
    }
  }
}

void check_finite(const Eigen::MatrixX3d& P, Eigen::Index v) {
  if (!std::isfinite(P(v, 0)) || !std::isfinite(P(v, 1)) || !std::isfinite(P(v, 2))) {
    throw Error(ErrorCode::InvalidArgument, "self_intersections: vertex " + std::to_string(v) +
                                                " has a coordinate that is "
                                                "not finite");
  }
}

}  // namespace

SelfIntersections self_intersections(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P) {
  for (Eigen::Index f = 0; f < F.rows(); ++f) check_face(F, P, f);
  for (Eigen::Index v = 0; v < P.rows(); ++v) check_finite(P, v);

  const std::int64_t m = F.rows();
  std::vector<Box> boxes(static_cast<std::size_t>(m));
  for (std::int64_t f = 0; f < m; ++f)
    boxes[static_cast<std::size_t>(f)] = box_of(corners_of(F, P, f));
  const FaceTree tree(boxes);

  const Found found = detail::blocked_reduce<Found>(
      m, kBlock, [&](Found& blk, std::int64_t first, std::int64_t last) {
        std::vector<std::int32_t> partners;
        for (std::int64_t f = first; f < last; ++f) {
          const detail::FaceCorners cf = corners_of(F, P, f);
          partners.clear();
          tree.query(boxes[static_cast<std::size_t>(f)], [&](std::int32_t g) {
            if (g > f && detail::faces_meet(cf, corners_of(F, P, g))) partners.push_back(g);
          });
          std::sort(partners.begin(), partners.end());
          blk.pairs += static_cast<std::int64_t>(partners.size());
          for (std::int32_t g : partners) {
            if (blk.sample.size() >= SelfIntersections::kSampleSize) break;
            blk.sample.push_back({static_cast<std::int32_t>(f), g});
          }
        }
      });
  return {found.pairs, found.sample};
}

bool faces_intersect(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& P, std::int32_t f,
                     std::int32_t g) {
  for (std::int32_t h : {f, g}) {
    if (h < 0 || h >= F.rows()) {
      throw Error(ErrorCode::InvalidArgument, "faces_intersect: face " + std::to_string(h) +
                                                  " outside [0, " + std::to_string(F.rows()) + ")");
    }
    check_face(F, P, h);
    for (int k = 0; k < 3; ++k) check_finite(P, F(h, k));
  }
  if (f == g) return false;
  return detail::faces_meet(corners_of(F, P, f), corners_of(F, P, g));
}

}  // namespace spheremorph
