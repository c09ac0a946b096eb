// camera.h: the camera of a render: a view direction and a perspective that frames every key
// shape, so that every frame of a morph (and every panel of a sheet) shares one camera.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "spheremorph/render/render.h"

namespace spheremorph::detail {

struct Camera {
  Eigen::Matrix4f view;        ///< world to eye: a rotation and a translation (no scale)
  Eigen::Matrix4f projection;  ///< eye to clip
};

/// The camera looking from `view` at the bounding sphere of every row of every shape (centred on
/// their bounding box), at a vertical field of view of 30° (the horizontal one when the picture
/// is taller than wide), with a margin of 4% around the sphere.
/// \pre `shapes` is not empty and its positions are finite; aspect = width / height > 0.
Camera frame_camera(const std::vector<Eigen::MatrixX3d>& shapes, View view, double aspect);

}  // namespace spheremorph::detail
