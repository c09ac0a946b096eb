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

/// A morph GLB as read_morph_glb reads it (shapes: base, base + target), or, for any other file
/// (a GLB without a morph target included), the mesh in it: every vertex as read, every polygon
/// as a fan of triangles, coloured by position_colours of its own positions, or of the positions
/// of `colours_from` when given (a file with the same number of vertices: render a sphere map in
/// the colours of its mesh, to see where each part went).
/// Mesh files are read with `read`'s limits.
/// \throw Error from the readers (Io, UnknownFormat, BadHeader, ...), and
///        Error(InvalidArgument) when `colours_from` has another number of vertices.
RenderInput read_render_input(const std::string& path, const std::string& colours_from = "",
                              const ReadOptions& read = {});

/// A colour per row: its position in the bounding box of V, as a soft RGB (x red, y green, z
/// blue, each in [0.2, 0.9]), so that nearby points get nearby colours.
Eigen::MatrixX3f position_colours(const Eigen::MatrixX3d& V);

}  // namespace spheremorph
