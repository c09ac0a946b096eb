// sphere_init.h: the initial sphere maps (paper §3.1) and our own robust one.
//
// Each takes a mesh in its normalisation frame (normalise.h) that is usable (closed, manifold,
// genus 0, oriented outward, no zero-area face) and returns one unit vector per vertex. The
// optimisation (sphere_optimise.h) needs a start where every face is positively oriented; an
// initialiser that cannot give one throws Error(MapFailed) saying why (collapse, no progress,
// iteration cap, folded faces left) rather than returning a bad map.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/progress.h"

namespace spheremorph {

// Every initialiser reports its progress under the stage "init".

struct InitResult {
  Eigen::MatrixX3d S;  ///< #V × 3 unit vectors
  int iterations = 0;  ///< smoothing iterations (laplace) or solver iterations; 0 when none
  std::string detail;  ///< one line on what was done (poles, cut vertex, ...)
};

struct LaplaceInitOptions {
  int max_iterations = 20000;  ///< cap on smoothing iterations
  ProgressFn progress;
};

/// Paper §3.1: radial projection S(V) = V / |V|; then, while any face is folded (exact test),
/// every vertex moves to the normalised area-weighted sum of the centroids of its incident faces.
/// \pre `centred` is usable (closed, manifold, genus 0, outward, no zero-area face) and in its
///      normalisation frame (centred_mesh).
/// \throw Error(MapFailed) on collapse (the vertices gather in a small cap), no progress, or the
///        iteration cap, naming the number of folded faces left.
/// \throw Error(InvalidArgument) for fewer than 4 vertices or faces, a non-finite coordinate, an
///        index out of range, or options.max_iterations < 0.
InitResult laplace_init(const Mesh& centred, const LaplaceInitOptions& options = {});

struct ThermalInitOptions {
  ProgressFn progress;
};

/// Paper §3.1 (Brechbühler, Gerig, Kübler 1995): poles at the ends of the mesh diameter;
/// latitude θ from the discrete Laplace equation (θ = 0 north, π south); longitude φ from a second
/// Laplace solve with a date line from pole to pole (steepest latitude ascent) across which φ
/// jumps by 2π; S = (sin θ cos φ, sin θ sin φ, cos θ). The result may have folded faces (the
/// caller decides).
/// \pre `centred` is usable (closed, manifold, genus 0, outward, no zero-area face) and in its
///      normalisation frame (centred_mesh).
/// \throw Error(MapFailed) when a solve fails (factorisation, non-finite result, singular system).
/// \throw Error(InvalidArgument) for fewer than 4 vertices or faces, an index out of range, a
///        non-finite coordinate, no path between the poles, or faces around a vertex that are not
///        one oriented fan.
/// \throw Error(TooLarge) for 2^31 or more vertices.
InitResult thermal_init(const Mesh& centred, const ThermalInitOptions& options = {});

struct TutteInitOptions {
  bool try_radial = true;  ///< use the radial projection when it is already fold-free
  ProgressFn progress;
};

/// Ours (`tutte`): if the radial projection is fold-free (exactly) and covers the sphere once it
/// is used as is (it is then the optimum of the paper objective); otherwise a Tutte embedding
/// (uniform weights) of the mesh minus one vertex star, with the star's link fixed on a convex
/// polygon, lifted to the sphere by inverse gnomonic (central) projection, which maps straight
/// edges to great-circle arcs and so keeps every face positively oriented; the removed vertex goes
/// to the south pole. In crowded regions (long limbs) rounding can leave folded faces; the detail
/// line counts them and the optimisation unfolds them.
/// \pre `centred` is usable (closed, manifold, genus 0, outward, no zero-area face) and in its
///      normalisation frame (centred_mesh).
///      Not checked: an index out of range is undefined behaviour.
/// \throw Error(MapFailed) if a solve fails.
/// \throw Error(Internal) when the link of the cut vertex is not one closed cycle (the mesh is not
///        usable).
InitResult tutte_init(const Mesh& centred, const TutteInitOptions& options = {});

struct ProgressiveInitOptions {
  ProgressFn progress;
  /// Coarse to fine: when the refinement has restored `levels[k]` vertices (ascending; counts
  /// of at least 4 and below #V), `at_level` gets the mesh refined so far (the alive vertices at
  /// their positions in `centred`, renumbered in increasing order of their ids, and the alive
  /// faces in increasing order of theirs), the id in `centred` of each of its vertices, and its
  /// map, which it may change if every face stays positive under the exact predicate (checked:
  /// Error(MapFailed) otherwise).
  std::vector<int> levels;
  std::function<void(const Mesh& partial, const std::vector<int>& ids, Eigen::MatrixX3d& S)>
      at_level;
  /// Each restored vertex and its neighbours move towards the middle of their rings and then
  /// towards their own directions (the paper objective's targets); false: only the first, for a
  /// map that `at_level` optimises for another objective.
  bool towards_directions = true;
};

/// Ours (`progressive`), the default: the radial projection when it is already a bijection (the
/// optimum of the paper objective); otherwise the mesh simplified by half-edge collapses (link
/// condition, shortest edges first) to a tetrahedron placed on a regular one, then refined collapse
/// by collapse: each restored vertex starts next to the vertex it was merged into, inside the wedge
/// where all its faces are positive (checked exactly), and it and its neighbours then move towards
/// their own directions as far as their faces allow. Fold-free by construction and close to the
/// radial directions.
/// \pre `centred` is usable (closed, manifold, genus 0, outward, no zero-area face) and in its
///      normalisation frame (centred_mesh).
///      Not checked: an index out of range is undefined behaviour.
/// \throw Error(MapFailed) if the simplification stops before a tetrahedron or a vertex finds no
///        valid place (never seen on a usable mesh).
InitResult progressive_init(const Mesh& centred, const ProgressiveInitOptions& options = {});

}  // namespace spheremorph
