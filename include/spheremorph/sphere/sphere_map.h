// sphere_map.h: the whole sphere-map stage: normalise, initial map, optimisation, certificate.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/core/names.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_init.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {

/// The initial map (paper §3.1: laplace, thermal; ours: tutte, progressive), or `auto`: each of
/// SphereMapOptions::fallback_order in turn until one gives a certified map.
enum class SphereInit { Laplace, Thermal, Tutte, Progressive, Auto };
/// The optimisation's objective (paper eq. 5, the area variant of eqs. 2–3, or ours: equiareal).
enum class SphereObjective { Paper, Area, Equiareal };

inline constexpr auto kSphereInitNames = make_name_table<SphereInit>({
    {SphereInit::Auto, "auto"},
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

/// "auto", "laplace", "thermal", "tutte", "progressive". Never throws.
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

/// The order in which SphereInit::Auto tries the initialisers (docs/sphere_map.md has the
/// figures). progressive: it certified every usable shared mesh, fastest, closest to the paper
/// objective's optimum. thermal: it certified every one too, faster than tutte on all but the
/// horse. tutte: fold-free in exact arithmetic, but its crowded start needs the most sweeps and
/// folds by rounding on the SMPL bodies. laplace last: it collapses or stalls on long limbs, and
/// running into its iteration cap is the slowest failure (32 s on the horse).
inline constexpr std::array<SphereInit, 4> kSphereInitFallbackOrder = {
    SphereInit::Progressive, SphereInit::Thermal, SphereInit::Tutte, SphereInit::Laplace};

struct SphereMapOptions {
  /// Auto (the default): the initialisers of `fallback_order` in turn, each attempt an initial
  /// map, the optimisation and the certificate, until one is certified. Any other value: that
  /// initialiser only, and its failure is the map's.
  SphereInit init = SphereInit::Auto;
  /// The attempts of Auto, in order (ignored otherwise); non-empty, without Auto.
  std::vector<SphereInit> fallback_order{kSphereInitFallbackOrder.begin(),
                                         kSphereInitFallbackOrder.end()};
  SphereObjective objective = SphereObjective::Equiareal;
  /// max_iterations, tolerance, unit_targets; targets (equiareal only) are taken on every level of
  /// the coarse-to-fine hierarchy, its coarsest level (or the start, without levels) first turned
  /// onto them (Kabsch, with three targets or more).
  OptimiseOptions optimise;
  int laplace_max_iterations = 20000;
  /// Reported under the stages "init", "optimise" and "certify".
  ProgressFn progress;
};

/// One attempt of SphereInit::Auto that gave no certified map.
struct SphereInitFailure {
  SphereInit init = SphereInit::Auto;
  ErrorCode code = ErrorCode::MapFailed;  ///< MapFailed or NotCertified
  std::string message;                    ///< the attempt's Error::message()
  double seconds = 0;                     ///< its initial map, optimisation and certificate
};

struct SphereMapStats {
  std::int64_t vertices = 0, faces = 0;
  std::int64_t constraints = 0;  ///< #V + 3 #F
  int init_iterations = 0;
  int iterations = 0;  ///< optimisation sweeps
  bool converged = false;
  std::string init_detail;
  /// The initialiser of this map (options.init, or the one of fallback_order that served); Auto
  /// only in stats not made by map_to_sphere.
  SphereInit init_used = SphereInit::Auto;
  /// The attempts that failed before `init_used` served, in order (always empty without Auto).
  std::vector<SphereInitFailure> init_failures;
  std::int64_t folded_at_start = 0;  ///< folded faces of the initial map (the optimisation starts)
  double objective_initial = 0;      ///< paper objective of the initial map (mean cosine)
  double objective_final = 0;        ///< and of the result
  double area_error_max = -1;        ///< objective area only: largest relative face-area deviation
  int global_steps = 0;              ///< objective equiareal only: whole-mesh steps taken
  /// Objective equiareal from the progressive start: the coarser levels of its hierarchy that were
  /// optimised before the whole mesh (0: none, e.g. when the start is the radial projection).
  int equiareal_levels = 0;
  /// Objective equiareal with optimise.targets only: per target, the angle (radians) from its
  /// vertex to its position at the end; and how many hard targets are held exactly there.
  std::vector<double> target_angle;
  int targets_pinned = 0;
  /// The normalisation, then the attempt that served (failed attempts: init_failures).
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
/// With options.init Auto, an attempt that fails with MapFailed or NotCertified (whether in the
/// initialiser, the optimisation or the certificate) is recorded in stats.init_failures and the
/// next initialiser of fallback_order runs from the same normalised mesh; any other error is
/// thrown at once, since it is about the input or the options (the same for every initialiser)
/// or a bug (Internal) that a fallback must not hide.
/// \pre `mesh` is usable (closed, manifold, genus 0, outward, no zero-area face: what
///      prepare_usable_mesh returns).
/// \throw Error(MapFailed) with an explicit init: when the initialiser fails, or its map had
///        folded faces and the result still has some. With Auto: when every attempt failed, the
///        message naming each initialiser with its error code and message, in order.
/// \throw Error(NotCertified) with an explicit init: when the result fails its certificate for
///        another reason (the message names the faces).
/// \throw Error(InvalidArgument) for an empty mesh, a non-finite coordinate, an index out of
///        range, a mesh the initialiser finds unusable, a negative option
///        (laplace_max_iterations when laplace is to run, also in fallback_order, checked before
///        any work; optimise.max_iterations, tolerance or floor_fraction for the area and
///        equiareal objectives), with Auto an empty fallback_order or one that names Auto, or
///        optimise.targets with an objective other than equiareal (or a bad target: see
///        optimise_equiareal).
/// \throw Error(ZeroArea) when the total area is zero.
/// \throw Error(Internal) when the tutte initialiser meets a mesh that is not usable.
/// \throw Error(TooLarge) (thermal init) for 2^31 or more vertices.
SphereMap map_to_sphere(const Mesh& mesh, const SphereMapOptions& options = {});

}  // namespace spheremorph
