// float32_range.h: what the float32 outputs (.glb, binary .stl, the morph's .glb) can hold.
//
// A float32 coordinate reaches about 3.4e38 and keeps its 24 bits only above 1.2e-38. The
// geometry itself is computed in doubles at any scale (core/scale_frame.h); what cannot be
// written as float32 without turning into infinity or losing its shape to rounding is refused
// before any work, never written wrong.
#pragma once

#include <Eigen/Core>
#include <string>

namespace spheremorph {

/// The largest |coordinate| a float32 output takes: the largest float32 (about 3.4e38).
inline constexpr double kFloat32Largest = 0x1.fffffep127;
/// The largest |coordinate| of the inputs of a morph: 2^124 (about 2.1e37), 16 times below the
/// float32 maximum, so that its in-between shapes (which may reach a little beyond both inputs)
/// stay finite too.
inline constexpr double kFloat32MorphLargest = 0x1p124;
/// The smallest half-extent (largest half-width of the bounding box on any axis) of a mesh a
/// float32 output takes: 2^-100 (about 7.9e-31). Smaller meshes would fall among float32's
/// subnormal numbers and lose their shape.
inline constexpr double kFloat32SmallestExtent = 0x1p-100;

/// What a writer of a float32 format suggests: a double format, or scaling.
inline constexpr const char* kFloat32WhatToDo =
    "write .obj or .ply instead (they keep doubles), or scale the mesh first "
    "('spheremorph convert IN OUT --scale S')";

/// Checks that the finite coordinates of V fit a float32 output: every |x| <= `largest`
/// (kFloat32Largest, or kFloat32MorphLargest for a morph's inputs) and a half-extent of 0 (a
/// single point) or >= kFloat32SmallestExtent. Non-finite coordinates are left to the writers
/// (NONFINITE). `what` names the mesh and the output for the message ("B for out.glb"),
/// `what_to_do` ends it.
/// \throw Error(OutOfRange) naming `what`, the vertex or the extent, the range, and what to do.
void check_float32_range(const Eigen::MatrixX3d& V, const std::string& what,
                         const std::string& what_to_do = kFloat32WhatToDo,
                         double largest = kFloat32Largest);

}  // namespace spheremorph
