// render_input.h: what `spheremorph render` draws, read from a file: a morph GLB (its two shapes,
// in A's colour turning into B's) or any mesh file, a sphere map included (coloured by position).
#pragma once

#include <Eigen/Core>
#include <string>

#include "spheremorph/io/io.h"
#include "spheremorph/render/render.h"

namespace spheremorph {

struct RenderInput {
  RenderScene scene;
  bool morph = false;  ///< a morph GLB: scene.shapes are A (t = 0) and B (t = 1)
};

/// What to draw of a morph GLB, and how to colour a mesh.
struct RenderInputOptions {
  /// A mesh file: colour it by the positions of this one (same number of vertices): a sphere
  /// map in the colours of its mesh, to see where each part went.
  std::string colours_from;
  /// A morph GLB: draw its merged mesh on the sphere (_SPHERE, the overlay of the two maps) in
  /// the colours of its positions on A, instead of the morph.
  bool sphere = false;
  /// A morph GLB: colour the surface by A's feature regions (_REGION_A).
  bool regions = false;
  ReadOptions read;  ///< the limits mesh files are read with
};

/// A morph GLB as read_morph_glb reads it (shapes: base, base + target), or, for any other file
/// (a GLB without a morph target included), the mesh in it: every vertex as read, every polygon
/// as a fan of triangles, coloured by position_colours of its own positions or of
/// `options.colours_from`'s.
/// \throw Error from the readers (Io, UnknownFormat, BadHeader, ...), and
///        Error(InvalidArgument) when `colours_from` has another number of vertices, or
///        `sphere` or `regions` is asked of a file that is not a morph GLB holding them (or
///        `colours_from` of a morph GLB).
RenderInput read_render_input(const std::string& path, const RenderInputOptions& options = {});

/// A colour per row: its position in the bounding box of V, as a soft RGB (x red, y green, z
/// blue, each in [0.2, 0.9]), so that nearby points get nearby colours.
Eigen::MatrixX3f position_colours(const Eigen::MatrixX3d& V);

}  // namespace spheremorph
