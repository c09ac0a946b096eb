// geodesic.h: geodesic distances on a triangle mesh by the heat method (Crane, Weischedel &
// Wardetzky 2013): diffuse heat from the source for a short time, normalise its gradient, and
// recover the distance whose gradient that is by one Poisson solve. Both sparse factorisations are
// computed once and reused for every source.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "spheremorph/core/mesh.h"

namespace spheremorph {

/// The factorisations of the heat method on one mesh; each `distances` call costs two solves.
class HeatGeodesic {
 public:
  /// Factors (M + t·L) and L + εM for `mesh`, with L the cotangent Laplacian, M the lumped mass
  /// matrix, t = (mean edge length)² × `time_factor` (1 is the method's recommendation) but at
  /// least (diagonal / 200)², the bounding box's diagonal (the heat decays like exp(-d / √t) and
  /// underflows beyond about 700 √t: without the floor a mesh of a million vertices lost its
  /// distances far from the source), and ε a relative 1e-10 that makes the Poisson matrix
  /// definite.
  /// \pre `mesh` is closed and connected, with faces of positive area.
  /// \throw Error(InvalidArgument) for an empty mesh or time_factor ≤ 0;
  ///   Error(Internal) when a factorisation fails.
  explicit HeatGeodesic(const Mesh& mesh, double time_factor = 1.0);
  ~HeatGeodesic();
  HeatGeodesic(HeatGeodesic&&) noexcept;
  HeatGeodesic& operator=(HeatGeodesic&&) noexcept;

  /// The distance of every vertex from vertex `source` (0 there, ≥ 0 everywhere), in mesh units.
  /// \throw Error(InvalidArgument) when `source` is not a vertex.
  Eigen::VectorXd distances(std::int32_t source) const;

 private:
  struct Factors;
  std::unique_ptr<Factors> factors_;
};

/// One call: the heat-method distances from `source` (factors once, solves once).
/// \throw as HeatGeodesic.
Eigen::VectorXd geodesic_distances(const Mesh& mesh, std::int32_t source);

}  // namespace spheremorph
