// morph_export.h: a morph as files.
//
// The glTF 2.0 binary holds one mesh whose base POSITION is the merged mesh at t = 0 (PA) and
// one morph target holding PB - PA (target 0; the in-between shapes of a non-linear
// interpolation follow it), normals for both (the target's as normal deltas), accessor
// min/max, the target named, and an animation that drives its weight 0 -> 1 -> 0 so that a
// plain glTF viewer (Blender, three.js, ...) plays the morph. It passes the Khronos glTF
// validator with no errors and no warnings. Optionally the primitive also carries custom vertex
// attributes for viewers (glTF's application-specific `_` names, which other viewers ignore):
// _SPHERE, each vertex's point on the unit sphere, and _REGION_A / _REGION_B, the feature region
// of the source vertex of A and of B nearest to it. Frames are OBJ files of the in-between shapes.
// Every file is written atomically (a failed run leaves no partial file); several outputs are
// staged and renamed into place together (io/output_files.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spheremorph/io/glb_bytes.h"
#include "spheremorph/morph/interpolate.h"
#include "spheremorph/overlay/merged_mesh.h"

namespace spheremorph {

class StagedOutputs;  // spheremorph/io/output_files.h

struct MorphGlbOptions {
  std::string target_name = "B";  ///< the morph target's name (mesh.extras.targetNames)
  std::string mesh_name = "morph";
  double seconds = 4.0;  ///< length of the 0 -> 1 -> 0 weight animation
  /// Write merged.S as _SPHERE (float32 VEC3). The overlay puts each merged vertex at one point
  /// of the sphere, where A's map and B's map meet, so one attribute holds both maps.
  bool sphere = false;
  /// When not empty, one region id per merged vertex (merged_vertex_regions), written as
  /// _REGION_A / _REGION_B: float32 SCALAR (exact for ids below 2^24), since a vertex
  /// attribute's elements must be 4-byte aligned and shaders read floats anyway.
  std::vector<std::int32_t> region_a, region_b;
  /// In-between shapes to carry as morph targets after B's, in order (e.g. an arap
  /// interpolation at t = k / K, k = 1 .. K − 1), each a row per merged vertex, with the time
  /// each is at (strictly increasing in (0, 1)). Target 0 is always B, so that a tool that
  /// knows one target shows A -> B; mesh.extras.targetTimes gives each target's t (1 first).
  /// A glTF morph target is a linear blend, so a non-linear interpolation is played as a
  /// cross-fade from each shape to the next: the animation's weights go one-hot from target to
  /// target (A, the in-betweens, B) and back. Empty: one target, B, and the weight 0 -> 1 -> 0.
  std::vector<Eigen::MatrixX3d> inbetweens;
  std::vector<double> inbetween_times;
};

/// Per merged vertex, the region of the corner of its source face (merged.face_a and bary_a for
/// A, face_b and bary_b for B) with the largest barycentric coordinate: the region of the source
/// vertex itself for a vertex of that mesh, of the nearer end of the crossed edge for a crossing.
/// `F` is that mesh's faces and `region` its Features::region.
/// \throw Error(InvalidArgument) when a face id is not a row of `F` or a corner has no region.
std::vector<std::int32_t> merged_vertex_regions(const std::vector<std::int32_t>& face,
                                                const Eigen::MatrixX3d& bary,
                                                const Eigen::MatrixX3i& F,
                                                const Eigen::VectorXi& region);

/// The GLB bytes of the morph.
/// \throw Error(InvalidArgument) on an empty mesh, PA and PB of different rows, a face index
///        that is not a row of PA, a position or a B − A delta that is not a finite float32,
///        `options.seconds` that is not a positive float32 (with a smaller half), or over 4 GiB;
///        with options.sphere, S of other rows or not finite; a region list neither empty nor
///        of #V ids in 0 .. 2^24.
/// \throw Error(Internal) when tinygltf cannot serialise the model.
/// The bytes of the file in its pieces (the data is never copied on the way out: write them with
/// StagedOutputs::stage(path, bytes.pieces()); GlbBytes::joined gives one string).
GlbBytes encode_morph_glb(const MergedMesh& merged, const MorphGlbOptions& options = {});
/// Writes encode_morph_glb to `path` atomically.
/// \throw Error(InvalidArgument) or Error(Internal) as encode_morph_glb.
/// \throw Error(Io) when writing fails.
void write_morph_glb(const std::string& path, const MergedMesh& merged,
                     const MorphGlbOptions& options = {});

/// Positions and base/target positions read back from a morph GLB (for tests and tools).
struct MorphGlbContents {
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d base;    ///< POSITION
  Eigen::MatrixX3d target;  ///< B: POSITION + the delta of the target at t = 1
  /// Every morph target as a shape (POSITION + its delta), in the order of their times
  /// (mesh.extras.targetTimes; without it the file's order); the last is `target`.
  std::vector<Eigen::MatrixX3d> targets;
  std::string target_name;
  int animations = 0;
  Eigen::MatrixX3d sphere;                       ///< _SPHERE, 0 rows when absent
  std::vector<std::int32_t> region_a, region_b;  ///< _REGION_A / _REGION_B, empty when absent
};
/// Reads a morph GLB written by write_morph_glb (or any one-mesh glTF binary with one or more
/// morph targets on its one primitive).
/// \throw Error(Io), Error(Empty), Error(Truncated), Error(TooLarge), Error(BadHeader) or
///        Error(BadIndex) from read_file and the glTF reader (which refuses external buffers).
/// \throw Error(BadHeader) when it is not a one-primitive triangle morph (targets >= 1) with
///        POSITION and indices in valid accessors.
/// \throw Error(BadIndex) for an index that is not a vertex.
MorphGlbContents read_morph_glb(const std::string& path);

/// Limits on a morph's OBJ frames, checked before any frame is made or written.
struct FramesBudget {
  int max_count = 10000;  ///< frames (render's --frames has the same cap)
  /// All frames together, by frames_obj_bytes (an upper bound of their size): 16 GiB.
  std::uint64_t max_bytes = std::uint64_t{16} << 30;
};

/// An upper bound on the bytes of `count` OBJ frames of a mesh of these counts: count ×
/// obj_bytes_bound(vertices, faces), saturating at UINT64_MAX. Never throws.
std::uint64_t frames_obj_bytes(std::int64_t vertices, std::int64_t faces, int count);

/// Checks the number of frames: at least 2, at most budget.max_count.
/// \throw Error(InvalidArgument) when count < 2; Error(TooLarge) over the cap, naming both.
void check_frame_count(int count, const FramesBudget& budget = {});

/// Checks the count, then the frames' predicted size (frames_obj_bytes) against the budget.
/// \throw Error(InvalidArgument) or Error(TooLarge) as check_frame_count; Error(TooLarge) when
///        the predicted size is over budget.max_bytes, naming the count, the bytes per frame and
///        the total.
void check_frames_size(std::int64_t vertices, std::int64_t faces, int count,
                       const FramesBudget& budget = {});

/// Stages in `out` the `count` OBJ files DIR/<stem>_<i>.obj (i zero-padded) at
/// frame_times(count), one per in-between shape of `interpolator` on the faces of `merged`,
/// after check_frames_size; DIR is made through out.create_folder when missing. Nothing is in
/// place until out.commit(). Returns the paths staged.
/// \pre `interpolator` has a row per vertex of `merged` (e.g. LinearInterpolator(merged)).
/// \throw Error(InvalidArgument) when count < 2, `stem` is empty or has a '/', or a face of
///        `merged` names a row the interpolator's positions lack.
/// \throw Error(TooLarge) over `budget` (before anything is made).
/// \throw Error(Io) when DIR cannot be created or a frame cannot be written.
std::vector<std::string> stage_frames_obj(StagedOutputs& out, const std::string& dir,
                                          const std::string& stem, const MergedMesh& merged,
                                          const Interpolator& interpolator, int count,
                                          const FramesBudget& budget = {});

/// stage_frames_obj, then commit: all frames are written, or none (and a DIR made for them is
/// removed again). Returns the paths written.
/// \throw as stage_frames_obj; Error(Io) when a frame cannot be renamed into place.
std::vector<std::string> write_frames_obj(const std::string& dir, const std::string& stem,
                                          const MergedMesh& merged,
                                          const Interpolator& interpolator, int count,
                                          const FramesBudget& budget = {});

}  // namespace spheremorph
