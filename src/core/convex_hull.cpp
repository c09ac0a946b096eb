// convex_hull.cpp: the convex hull through Qhull (convex_hull.h).
#include "core/convex_hull.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "spheremorph/core/errors.h"

namespace spheremorph::detail {
namespace {

/// Qhull's error text, captured through a memory stream so that the library never prints.
class ErrorStream {
 public:
  ErrorStream() : file_(open_memstream(&text_, &size_)) {}
  ~ErrorStream() {
    if (file_) std::fclose(file_);
    std::free(text_);
  }
  ErrorStream(const ErrorStream&) = delete;
  ErrorStream& operator=(const ErrorStream&) = delete;
  FILE* file() const { return file_; }
  std::string text() {
    if (!file_) return {};
    std::fflush(file_);
    std::string s(text_ ? text_ : "", size_);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
  }

 private:
  char* text_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_;
};

}  // namespace

ConvexHull convex_hull(const Eigen::MatrixX3d& V, bool triangulate) {
  std::vector<coordT> points(static_cast<std::size_t>(V.rows()) * 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) points[3 * static_cast<std::size_t>(v) + k] = V(v, k);
  }
  ErrorStream err;
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, err.file());
  char plain[] = "qhull", triangulated[] = "qhull Qt";
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(V.rows()), points.data(), False,
                                     triangulate ? triangulated : plain, nullptr, err.file());
  ConvexHull hull;
  if (exit_code == 0) {
    facetT* facet;
    FORALLfacets {
      hull.planes.push_back({facet->normal[0], facet->normal[1], facet->normal[2], facet->offset});
      if (!triangulate) continue;
      std::array<std::int32_t, 3> t{};
      int corners = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        if (corners < 3) t[static_cast<std::size_t>(corners)] = qh_pointid(qh, vertex->point);
        ++corners;
      }
      if (corners != 3) continue;  // not simplicial: cannot happen with Qt
      // Counter-clockwise seen from outside: its normal along the facet's outward normal.
      const Eigen::Vector3d a = V.row(t[0]), b = V.row(t[1]), c = V.row(t[2]);
      const Eigen::Vector3d outward(facet->normal[0], facet->normal[1], facet->normal[2]);
      if ((b - a).cross(c - a).dot(outward) < 0) std::swap(t[1], t[2]);
      hull.triangles.push_back(t);
    }
    vertexT* vertex;
    FORALLvertices { hull.vertices.push_back(qh_pointid(qh, vertex->point)); }
  }
  qh_freeqhull(qh, !qh_ALL);
  int long_left = 0, total_left = 0;
  qh_memfreeshort(qh, &long_left, &total_left);
  if (exit_code != 0 || hull.planes.empty()) {
    throw Error(ErrorCode::Internal, "the convex hull of " + std::to_string(V.rows()) +
                                         " vertices failed (Qhull exit " +
                                         std::to_string(exit_code) + "): " + err.text());
  }
  std::sort(hull.vertices.begin(), hull.vertices.end());
  return hull;
}

}  // namespace spheremorph::detail
