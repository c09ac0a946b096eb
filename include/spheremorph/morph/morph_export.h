// morph_export.h: a morph as files.
//
// The glTF 2.0 binary holds one mesh whose base POSITION is the merged mesh at t = 0 (PA) and
// one morph target holding PB - PA, normals for both (the target's as normal deltas), accessor
// min/max, the target named, and an animation that drives its weight 0 -> 1 -> 0 so that a
// plain glTF viewer (Blender, three.js, ...) plays the morph. It passes the Khronos glTF
// validator with no errors and no warnings. Frames are OBJ files of the in-between shapes.
// Every file is written atomically (a failed run leaves no partial file).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spheremorph/morph/interpolate.h"
#include "spheremorph/overlay/merged_mesh.h"

namespace spheremorph {

struct MorphGlbOptions {
  std::string target_name = "B";  ///< the morph target's name (mesh.extras.targetNames)
  std::string mesh_name = "morph";
  double seconds = 4.0;  ///< length of the 0 -> 1 -> 0 weight animation
};

/// The GLB bytes of the morph. \throw Error(InvalidArgument) on an empty mesh or non-finite
/// positions.
std::vector<unsigned char> encode_morph_glb(const MergedMesh& merged,
                                            const MorphGlbOptions& options = {});
/// Writes encode_morph_glb to `path` atomically. \throw Error(Io).
void write_morph_glb(const std::string& path, const MergedMesh& merged,
                     const MorphGlbOptions& options = {});

/// Positions and base/target positions read back from a morph GLB (for tests and tools).
struct MorphGlbContents {
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d base;    ///< POSITION
  Eigen::MatrixX3d target;  ///< POSITION + the first morph target's POSITION delta
  std::string target_name;
  int animations = 0;
};
/// \throw Error(...) from the glTF reader, Error(BadHeader) when it is not a one-target morph.
MorphGlbContents read_morph_glb(const std::string& path);

/// Writes `count` OBJ files DIR/<stem>_<i>.obj (i zero-padded) at frame_times(count), one per
/// in-between shape of `interpolator` on the faces of `merged`. Creates DIR when missing.
/// Returns the paths written. \throw Error(InvalidArgument) when count < 2, Error(Io).
std::vector<std::string> write_frames_obj(const std::string& dir, const std::string& stem,
                                          const MergedMesh& merged,
                                          const Interpolator& interpolator, int count);

}  // namespace spheremorph
