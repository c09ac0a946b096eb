// sphere_map.h: the whole sphere-map stage: normalise, initial map, optimisation, certificate.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "spheremorph/core/mesh.h"
#include "spheremorph/core/names.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_init.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {

/// The initial map (paper §3.1: laplace, thermal; ours: tutte, progressive).
enum class SphereInit { Laplace, Thermal, Tutte, Progressive };
/// The optimisation's objective (paper eq. 5, the area variant of eqs. 2–3, or ours: equiareal).
enum class SphereObjective { Paper, Area, Equiareal };

inline constexpr auto kSphereInitNames = make_name_table<SphereInit>({
    {SphereInit::Laplace, "laplace"},
    {SphereInit::Thermal, "thermal"},
    {SphereInit::Tutte, "tutte"},
    {SphereInit::Progressive, "progressive"},
});
inline constexpr auto kSphereObjectiveNames = make_name_table<SphereObjective>({
    {SphereObjective::Paper, "paper"},
    {SphereObjective::Area, "area"},
    {SphereObjective::Equiareal, "equiareal"},
});

/// "laplace", "thermal", "tutte", "progressive". Never throws.
inline const char* sphere_init_name(SphereInit init) { return kSphereInitNames.name(init); }
/// nullopt when `name` is none of them. Never throws.
inline std::optional<SphereInit> parse_sphere_init(std::string_view name) {
  return kSphereInitNames.parse(name);
}
/// "paper", "area", "equiareal". Never throws.
inline const char* sphere_objective_name(SphereObjective objective) {
  return kSphereObjectiveNames.name(objective);
}
/// nullopt when `name` is none of them. Never throws.
inline std::optional<SphereObjective> parse_sphere_objective(std::string_view name) {
  return kSphereObjectiveNames.parse(name);
}

struct SphereMapOptions {
  /// progressive: on the benchmark (bench/sphere_map) it certified every usable shared mesh,
  /// fastest, with the best paper objective; thermal and tutte are harmonic maps that crowd long
  /// limbs, laplace stalls on them.
  SphereInit init = SphereInit::Progressive;
  SphereObjective objective = SphereObjective::Paper;
  OptimiseOptions optimise;  ///< max_iterations, tolerance, unit_targets
  int laplace_max_iterations = 20000;
  /// Reported under the stages "init", "optimise" and "certify".
  ProgressFn progress;
};

struct SphereMapStats {
  std::int64_t vertices = 0, faces = 0;
  std::int64_t constraints = 0;  ///< #V + 3 #F
  int init_iterations = 0;
  int iterations = 0;  ///< optimisation sweeps
  bool converged = false;
  std::string init_detail;
  std::int64_t folded_at_start = 0;  ///< folded faces of the initial map (the optimisation starts)
  double objective_initial = 0;      ///< paper objective of the initial map (mean cosine)
  double objective_final = 0;        ///< and of the result
  double area_error_max = -1;        ///< objective area only: largest relative face-area deviation
  double seconds_normalise = 0, seconds_init = 0, seconds_optimise = 0, seconds_certify = 0;
};

struct SphereMap {
  Eigen::MatrixX3d S;  ///< #V × 3 unit vectors, same vertex order as the mesh
  Frame frame;         ///< the normalisation of the input
  SphereMapStats stats;
  SphereCertificate certificate;
  DistortionStats distortion;
};

/// Maps a usable mesh onto the unit sphere and certifies the result.
/// The optimisation starts from the initial map even when it has folded faces (it never makes
/// them worse and usually unfolds them).
/// \pre `mesh` is usable (closed, manifold, genus 0, outward, no zero-area face: what
///      prepare_usable_mesh returns).
/// \throw Error(MapFailed) when the initialiser fails, or its map had folded faces and the result
///        still has some.
/// \throw Error(NotCertified) when the result fails its certificate for another reason (the
///        message names the faces).
/// \throw Error(InvalidArgument) for an empty mesh, a non-finite coordinate, an index out of
///        range, a mesh the initialiser finds unusable, or a negative option
///        (laplace_max_iterations for the laplace init; optimise.max_iterations, tolerance or
///        floor_fraction for the area and equiareal objectives).
/// \throw Error(ZeroArea) when the total area is zero.
/// \throw Error(Internal) when the tutte initialiser meets a mesh that is not usable.
/// \throw Error(TooLarge) (thermal init) for 2^31 or more vertices.
SphereMap map_to_sphere(const Mesh& mesh, const SphereMapOptions& options = {});

}  // namespace spheremorph
