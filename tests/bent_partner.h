// bent_partner.h: the ground-truth partners of ground truth 2 (issue 11), which the tests and
// bench_correspondence share: a mesh bent about its middle axis, stretched along its minor axis,
// given two soft bulges, a random rotation, a scale and a translation, and optionally a 1-to-4
// subdivision. Its first #V vertices are the mesh's, moved: vertex i of the mesh corresponds to
// vertex i of the partner. The randomness uses no distribution of the standard library (those
// are not specified bit for bit), so every run and every standard library makes the same partner.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/subdivide.h"

namespace spheremorph::test {

/// Uniform in [0, 1) from the top 53 bits.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// A standard normal number (Box-Muller).
inline double gaussian(std::mt19937_64& rng) {
  const double u1 = 1 - uniform01(rng);  // in (0, 1]
  const double u2 = uniform01(rng);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
}

/// The partner (header comment): each point turned about the middle principal axis by an angle
/// linear in its major coordinate, up to ±bend_deg at the ends; stretched by 15% along the minor
/// axis; two gaussian bulges along it; then the random motion, scale 1.7.
inline Mesh bent_partner(const Mesh& mesh, std::uint64_t seed, double bend_deg, bool subdivide) {
  std::mt19937_64 rng(seed);
  const Eigen::Index n = mesh.V.rows();
  const Eigen::RowVector3d centre = mesh.V.colwise().mean();
  const double diagonal = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
  const Eigen::MatrixX3d X = (mesh.V.rowwise() - centre) / diagonal;

  // Principal axes: eigenvalues in increasing order, so column 0 is the minor axis.
  const Eigen::Matrix3d covariance = X.transpose() * X / static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(covariance);
  const Eigen::Vector3d major = axes.eigenvectors().col(2);
  const Eigen::Vector3d middle = axes.eigenvectors().col(1);
  const Eigen::Vector3d minor = axes.eigenvectors().col(0);

  const Eigen::VectorXd along = X * major;
  const double reach = along.cwiseAbs().maxCoeff();
  const double bend = bend_deg * std::numbers::pi / 180;
  Eigen::MatrixX3d Y(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::AngleAxisd turn(bend * along(i) / reach, middle);
    Y.row(i) = (turn * X.row(i).transpose()).transpose();
  }
  Y += 0.15 * (Y * minor) * minor.transpose();
  for (int k = 0; k < 2; ++k) {
    const Eigen::RowVector3d q = X.row(static_cast<Eigen::Index>(rng() % n));
    const Eigen::VectorXd falloff =
        (-(X.rowwise() - q).rowwise().squaredNorm() / 0.02).array().exp().matrix();
    Y += 0.03 * falloff * minor.transpose();
  }
  // A random rotation (uniform: a normalised gaussian quaternion), scale 1.7 and a translation.
  Eigen::Quaterniond quaternion;
  quaternion.coeffs() << gaussian(rng), gaussian(rng), gaussian(rng), gaussian(rng);
  const Eigen::Matrix3d rotation = quaternion.normalized().toRotationMatrix();
  Eigen::RowVector3d shift;
  shift << gaussian(rng), gaussian(rng), gaussian(rng);
  Mesh partner;
  partner.V =
      ((Y * rotation.transpose()) * (diagonal * 1.7)).rowwise() + (centre + diagonal * shift);
  partner.F = mesh.F;
  return subdivide ? subdivide_midpoint(partner, 1) : partner;
}

}  // namespace spheremorph::test
