// normalise.cpp: the normalisation frame (area-weighted centroid and largest vertex distance) and
// the maps into and out of it.
//
// Precision: the centroid is accumulated relative to the bounding-box centre and in units of a
// power of two near the box size, so that the result does not depend on where the mesh sits or
// how large it is (a mesh at 1e6 of size 1e-3, or of size 1e-200, gets the same relative
// accuracy), and the cross products can neither underflow nor overflow. The power of two makes
// the rescaling exact. Sums are Neumaier-compensated over fixed blocks of faces added in order, so
// the frame does not depend on the number of threads.
#include "spheremorph/sphere/normalise.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/blocked.h"
#include "core/numeric.h"
#include "spheremorph/core/errors.h"

namespace spheremorph {
namespace {

// Faces per partial sum: fixed, for determinism. It decides how the centroid's sums are rounded,
// and the frame moves every vertex of every sphere map: changing it changes their last bits.
constexpr std::int64_t kBlock = 8192;

/// Partial sums of one block of faces: twice the area, and twice the area times the centroid.
struct AreaMoments {
  detail::CompensatedSum area;
  std::array<detail::CompensatedSum, 3> moment;
  void add(const AreaMoments& later) {
    area.add(later.area);
    for (int k = 0; k < 3; ++k) moment[k].add(later.moment[k]);
  }
};

void check_input(const Mesh& mesh) {
  const Eigen::Index nv = mesh.V.rows(), nf = mesh.F.rows();
  if (nv == 0 || nf == 0) {
    throw Error(ErrorCode::InvalidArgument, "normalise: empty mesh (" +
                                                detail::count_of(nv, "vertex", "vertices") + ", " +
                                                detail::count_of(nf, "face") + ")");
  }
  std::int64_t bad = 0, first = -1;
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (!mesh.V.row(v).allFinite()) {
      if (bad++ == 0) first = v;
    }
  }
  if (bad > 0) {
    const auto p = mesh.V.row(first);
    throw Error(ErrorCode::InvalidArgument,
                "normalise: vertex " + std::to_string(first) + " has a non-finite coordinate (" +
                    detail::shortest(p(0)) + ", " + detail::shortest(p(1)) + ", " +
                    detail::shortest(p(2)) + "); " + detail::count_of(bad, "vertex", "vertices") +
                    " in all");
  }
  for (Eigen::Index f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, k);
      if (i < 0 || i >= nv) {
        throw Error(ErrorCode::InvalidArgument,
                    "normalise: face " + std::to_string(f) + " has vertex index " +
                        std::to_string(i) + " out of range (" +
                        detail::count_of(nv, "vertex", "vertices") + ")");
      }
    }
  }
}

}  // namespace

Frame normalisation_frame(const Mesh& mesh) {
  check_input(mesh);
  const Eigen::MatrixX3d& V = mesh.V;
  const Eigen::MatrixX3i& F = mesh.F;

  // Reference point and unit: the box centre (halves first, so that it cannot overflow) and a
  // power of two not below the largest half-extent.
  const Eigen::RowVector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  const Eigen::RowVector3d ref = lo / 2 + hi / 2;
  const double extent = std::max((hi / 2 - lo / 2).maxCoeff(), 0.0);
  int exponent = 0;
  if (extent > 0) std::frexp(extent, &exponent);
  const double unit = std::ldexp(1.0, exponent), inv_unit = std::ldexp(1.0, -exponent);
  auto local = [&](int v) -> Eigen::Vector3d { return ((V.row(v) - ref) * inv_unit).transpose(); };

  const Eigen::Index nf = F.rows();
  const AreaMoments total = detail::blocked_reduce<AreaMoments>(
      nf, kBlock, [&](AreaMoments& m, Eigen::Index begin, Eigen::Index end) {
        for (Eigen::Index f = begin; f < end; ++f) {
          const Eigen::Vector3d p0 = local(F(f, 0)), p1 = local(F(f, 1)), p2 = local(F(f, 2));
          const double twice_area = (p1 - p0).cross(p2 - p0).norm();
          const Eigen::Vector3d centroid = (p0 + p1 + p2) / 3;
          m.area.add(twice_area);
          for (int k = 0; k < 3; ++k) m.moment[k].add(twice_area * centroid(k));
        }
      });
  const double area = total.area.value();
  if (!(area > 0)) {
    throw Error(ErrorCode::ZeroArea, "normalise: the total surface area is zero (all " +
                                         detail::count_of(nf, "face") + " are degenerate)");
  }
  const Eigen::RowVector3d centre_local(total.moment[0].value() / area,
                                        total.moment[1].value() / area,
                                        total.moment[2].value() / area);

  Frame frame;
  frame.centre = ref + centre_local * unit;
  // The scale from the very differences to_frame will take, so that the farthest vertex lands on
  // the unit sphere up to the rounding of one division.
  double max_sq = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    max_sq = std::max(max_sq, ((V.row(v) - frame.centre) * inv_unit).squaredNorm());
  }
  frame.scale = std::sqrt(max_sq) * unit;
  return frame;
}

Eigen::MatrixX3d to_frame(const Frame& frame, const Eigen::MatrixX3d& V) {
  return (V.rowwise() - frame.centre) / frame.scale;
}

Eigen::MatrixX3d from_frame(const Frame& frame, const Eigen::MatrixX3d& V) {
  return (V * frame.scale).rowwise() + frame.centre;
}

Mesh centred_mesh(const Mesh& mesh, Frame* frame) {
  const Frame f = normalisation_frame(mesh);
  if (frame) *frame = f;
  return Mesh{to_frame(f, mesh.V), mesh.F};
}

}  // namespace spheremorph
