// baseline.h: the yardsticks of the sphere-map benchmarks. Choi's times on the same meshes (the
// anchors of issue 3), and the unit of time: one sparse Cholesky factorisation and
// solve (Eigen::SimplicialLDLT, AMD ordering) of the cotangent Laplacian of the mesh, shifted by
// 1e-8 times its mean diagonal so that it is definite. Most sphere-map methods are a few such
// solves (Choi's linear conformal map is), so seconds over this carry between machines better
// than seconds do.
#pragma once

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cstdio>
#include <string_view>

#include "common.h"
#include "core/laplacian.h"
#include "spheremorph/core/mesh.h"

namespace spheremorph::bench {

/// Choi's linear spherical conformal map (Octave, 2 cores; issue 3) on a mesh.
struct ChoiAnchor {
  const char* what;
  const char* model;  ///< our stand-in, as bench_sphere_map labels it
  const char* file;   ///< the shared mesh it is, as it is (nullptr: a subdivided stand-in)
  double seconds;
  const char* note;
};
inline constexpr ChoiAnchor kChoiAnchors[] = {
    {"spot_small 829 v", "spot_small", "spot_small.obj", 0.027, ""},
    {"spot 2930 v", "spot", "spot.obj", 0.081, ""},
    {"armadillo 14587 v", "armadillo", "armadillo.obj", 0.37, ""},
    {"horse 48485 v", "horse", "horse.ply", 1.30, "Choi: 1129 flipped faces"},
    {"head bust 134k v", "cat x2", nullptr, 4.55, "ours: cat x2 stands in"},
};

/// Choi's seconds on the shared mesh `file` as it is; -1 when there is no anchor for it.
inline double choi_seconds(std::string_view file) {
  for (const ChoiAnchor& a : kChoiAnchors)
    if (a.file && file == a.file) return a.seconds;
  return -1;
}

/// Choi's seconds on the model labelled `model` (as bench_sphere_map labels it, e.g. "cat x2");
/// -1 when there is no anchor for it.
inline double choi_seconds_of_model(std::string_view model) {
  for (const ChoiAnchor& a : kChoiAnchors)
    if (model == a.model) return a.seconds;
  return -1;
}

/// The best of `runs` timings of the baseline on `mesh`, in seconds; -1 when it fails.
inline double baseline_seconds(const Mesh& mesh, int runs) {
  detail::SparseMatrix L = detail::cotangent_laplacian(mesh.V, mesh.F);
  const double shift = 1e-8 * L.diagonal().sum() / static_cast<double>(L.rows());
  for (Eigen::Index i = 0; i < L.rows(); ++i) L.coeffRef(i, i) += shift;
  const Eigen::VectorXd b =
      mesh.V.col(0) - Eigen::VectorXd::Constant(L.rows(), mesh.V.col(0).mean());
  double best = 1e300;
  for (int r = 0; r < runs; ++r) {
    const Clock::time_point t0 = Clock::now();
    Eigen::SimplicialLDLT<detail::SparseMatrix> ldlt(L);
    const Eigen::VectorXd x = ldlt.solve(b);
    best = std::min(best, seconds_since(t0));
    if (ldlt.info() != Eigen::Success || !x.allFinite()) {
      std::fprintf(stderr, "  baseline: the factorisation failed\n");
      return -1;
    }
  }
  return best;
}

}  // namespace spheremorph::bench
