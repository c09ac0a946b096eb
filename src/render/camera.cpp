// camera.cpp: see camera.h.
#include "render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace spheremorph::detail {
namespace {

constexpr double kFieldOfView = 30.0 * std::numbers::pi / 180.0;
constexpr double kMargin = 1.04;

/// The direction from the centre to the eye, and the picture's up.
void direction_of(View view, Eigen::Vector3d& eye, Eigen::Vector3d& up) {
  up = Eigen::Vector3d::UnitY();
  eye = Eigen::Vector3d(1.0, 0.8, 1.4).normalized();  // iso
  switch (view) {
    case View::Front:
      eye = Eigen::Vector3d::UnitZ();
      break;
    case View::Side:
      eye = Eigen::Vector3d::UnitX();
      break;
    case View::Top:
      eye = Eigen::Vector3d::UnitY();
      up = -Eigen::Vector3d::UnitZ();
      break;
    case View::Iso:
      break;
  }
}

}  // namespace

Camera frame_camera(const std::vector<Eigen::MatrixX3d>& shapes, View view, double aspect) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::MatrixX3d& S : shapes) {
    if (S.rows() == 0) continue;
    lo = lo.cwiseMin(S.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(S.colwise().maxCoeff().transpose());
  }
  if (!(lo.array() <= hi.array()).all()) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  double radius = 0;
  for (const Eigen::MatrixX3d& S : shapes) {
    if (S.rows() > 0)
      radius = std::max(radius, (S.rowwise() - centre.transpose()).rowwise().norm().maxCoeff());
  }
  if (!(radius > 0)) radius = 1;

  Eigen::Vector3d eye_dir, up;
  direction_of(view, eye_dir, up);
  // The narrower field of view is the 30° one, whichever way the picture is longer.
  const double half = 0.5 * kFieldOfView;
  const double distance = kMargin * radius / std::sin(half);
  const Eigen::Vector3d eye = centre + distance * eye_dir;

  const Eigen::Vector3d z = eye_dir;  // the eye looks along -z
  const Eigen::Vector3d x = up.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = x.transpose();
  V.block<1, 3>(1, 0) = y.transpose();
  V.block<1, 3>(2, 0) = z.transpose();
  V.block<3, 1>(0, 3) = -(V.block<3, 3>(0, 0) * eye);

  const double near_plane = std::max(distance - 1.5 * radius, 1e-3 * distance);
  const double far_plane = distance + 1.5 * radius;
  const double f = 1.0 / std::tan(half);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
  P(2, 3) = 2 * far_plane * near_plane / (near_plane - far_plane);
  P(3, 2) = -1;
  if (aspect < 1) {  // a tall picture: the horizontal field of view is the 30°
    P(0, 0) = f;
    P(1, 1) = f * aspect;
  }
  return {V.cast<float>(), P.cast<float>()};
}

}  // namespace spheremorph::detail
