// baseline.h: the unit of time of the sphere-map benchmarks: one sparse Cholesky factorisation and
// solve (Eigen::SimplicialLDLT, AMD ordering) of the cotangent Laplacian of the mesh, shifted by
// 1e-8 times its mean diagonal so that it is definite. Most sphere-map methods are a few such
// solves (Choi's linear conformal map is), so seconds over this carry between machines better
// than seconds do.
#pragma once

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cstdio>

#include "common.h"
#include "core/laplacian.h"
#include "spheremorph/core/mesh.h"

namespace spheremorph::bench {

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
