// geodesic.cpp: the heat method with both factorisations reused (geodesic.h).
#include "spheremorph/features/geodesic.h"

#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/laplacian.h"
#include "core/parallel.h"
#include "core/side_by_side.h"
#include "core/sparse_ldlt.h"
#include "spheremorph/core/errors.h"

namespace spheremorph {
namespace {

constexpr double kDecayShare = 200;  ///< √t ≥ the bounding box's diagonal / kDecayShare

}  // namespace

struct HeatGeodesic::Factors {
  Mesh mesh;
  detail::SparseLDLT heat, poisson;  ///< one pattern, so one ordering
  /// Per face and corner: the cotangent of the corner's angle; per face: its area and normal.
  Eigen::MatrixX3d cot;
  Eigen::VectorXd area;
  Eigen::MatrixX3d normal;
};

HeatGeodesic::HeatGeodesic(const Mesh& mesh, double time_factor)
    : factors_(std::make_unique<Factors>()) {
  if (mesh.V.rows() == 0 || mesh.F.rows() == 0) {
    throw Error(ErrorCode::InvalidArgument, "geodesic distances need a mesh with faces");
  }
  if (!(time_factor > 0)) {
    throw Error(ErrorCode::InvalidArgument, "the heat method's time factor must be positive");
  }
  Factors& f = *factors_;
  f.mesh = mesh;
  const Eigen::MatrixX3d& V = mesh.V;
  const Eigen::MatrixX3i& F = mesh.F;
  const Eigen::Index nf = F.rows(), nv = V.rows();
  f.cot.resize(nf, 3);
  f.area.resize(nf);
  f.normal.resize(nf, 3);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(nv);
  double edge_sum = 0;
  for (Eigen::Index i = 0; i < nf; ++i) {
    const Eigen::Vector3d p[3] = {V.row(F(i, 0)), V.row(F(i, 1)), V.row(F(i, 2))};
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double twice_area = std::max(n.norm(), 1e-300);
    f.area[i] = 0.5 * twice_area;
    f.normal.row(i) = n / twice_area;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      f.cot(i, k) = u.dot(w) / twice_area;
      mass[F(i, k)] += f.area[i] / 3;
      edge_sum += u.norm();
    }
  }
  const double h = edge_sum / (3.0 * static_cast<double>(nf));
  // The heat of one backward-Euler step decays like exp(-d / √t): beyond about 700 √t it
  // underflows to zero, its gradient is lost and the distances there are wrong. With t = h² a
  // mesh of a million vertices spans thousands of edges, so √t is kept at a kDecayShare-th of
  // the bounding box's diagonal at least (meshes up to about 40k vertices keep t = h²).
  const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  const double root_t = std::max(std::sqrt(time_factor) * h, diagonal / kDecayShare);
  const detail::SparseMatrix L = detail::cotangent_laplacian(V, F);
  detail::SparseMatrix M(nv, nv);
  std::vector<Eigen::Triplet<double>> diag;
  diag.reserve(static_cast<std::size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v) diag.emplace_back(v, v, mass[v]);
  M.setFromTriplets(diag.begin(), diag.end());
  const double eps = 1e-10 * L.diagonal().sum() / mass.sum();
  const detail::SparseMatrix heat = M + (root_t * root_t) * L, poisson = L + eps * M;
  f.heat.analyze(heat);
  f.poisson.analyze(poisson, f.heat);
  // The two factorisations side by side on large meshes (the same factors either way).
  bool ok[2] = {false, false};
  detail::side_by_side(
      nv >= detail::kParallelFactorVertices && omp_get_max_threads() > 1,
      [&] { ok[0] = f.heat.factorize(heat); }, [&] { ok[1] = f.poisson.factorize(poisson); });
  if (!ok[0] || !ok[1]) {
    throw Error(ErrorCode::Internal, "the heat method's factorisation failed on a mesh of " +
                                         std::to_string(nv) + " vertices");
  }
}

HeatGeodesic::~HeatGeodesic() = default;
HeatGeodesic::HeatGeodesic(HeatGeodesic&&) noexcept = default;
HeatGeodesic& HeatGeodesic::operator=(HeatGeodesic&&) noexcept = default;

Eigen::VectorXd HeatGeodesic::distances(std::int32_t source) const {
  const Factors& f = *factors_;
  const Eigen::MatrixX3d& V = f.mesh.V;
  const Eigen::MatrixX3i& F = f.mesh.F;
  if (source < 0 || source >= V.rows()) {
    throw Error(ErrorCode::InvalidArgument, "geodesic source " + std::to_string(source) +
                                                " is not a vertex (the mesh has " +
                                                std::to_string(V.rows()) + ")");
  }
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(V.rows());
  delta[source] = 1;
  const Eigen::VectorXd u = f.heat.solve(delta);
  // X = −∇u / |∇u| per face, then its integrated divergence at every vertex.
  Eigen::VectorXd divergence = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index i = 0; i < F.rows(); ++i) {
    const Eigen::Vector3d n = f.normal.row(i).transpose();
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d opposite = V.row(F(i, (k + 2) % 3)) - V.row(F(i, (k + 1) % 3));
      grad += u[F(i, k)] * n.cross(opposite);
    }
    const double norm = grad.norm();
    if (!(norm > 0)) continue;
    const Eigen::Vector3d X = -grad / norm;
    for (int k = 0; k < 3; ++k) {
      const int a = F(i, k), b = F(i, (k + 1) % 3), c = F(i, (k + 2) % 3);
      const Eigen::Vector3d to_b = V.row(b) - V.row(a), to_c = V.row(c) - V.row(a);
      // cot of the angle at c (opposite edge ab) and at b (opposite edge ac).
      divergence[a] +=
          0.5 * (f.cot(i, (k + 2) % 3) * to_b.dot(X) + f.cot(i, (k + 1) % 3) * to_c.dot(X));
    }
  }
  Eigen::VectorXd phi = f.poisson.solve(-divergence);
  phi.array() -= phi[source];
  return phi.cwiseMax(0.0);
}

Eigen::VectorXd geodesic_distances(const Mesh& mesh, std::int32_t source) {
  return HeatGeodesic(mesh).distances(source);
}

}  // namespace spheremorph
