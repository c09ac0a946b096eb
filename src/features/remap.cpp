// remap.cpp: the constrained map of B (remap.h): a rotation that brings the pairs together, then
// the equiareal optimiser with one soft target per pair, then the certificate.
#include "spheremorph/features/remap.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "core/rotation_fit.h"
#include "core/stopwatch.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_map.h"
#include "spheremorph/sphere/sphere_optimise.h"

namespace spheremorph {
namespace {

/// The proper rotation R minimising Σ w |R p − q|² (Kabsch).
Eigen::Matrix3d kabsch(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q,
                       const std::vector<double>& w) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) H += w[i] * q[i] * p[i].transpose();
  return detail::rotation_from_correlation(H);
}

double angle_between(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  return std::atan2(x.cross(y).norm(), x.dot(y));
}

/// RemapOptions::coarse_to_fine: B mapped afresh with the targets into `out`; false, with `out`
/// untouched, when the progressive start fails or the map is not certified, so that the caller
/// remaps from map_b instead.
bool fresh_map(const Mesh& B, const std::vector<SphereTarget>& targets, const ProgressFn& progress,
               RemapResult& out) {
  SphereMapOptions o;
  o.objective = SphereObjective::Equiareal;
  o.init = SphereInit::Progressive;
  o.optimise.targets = targets;
  o.progress = nested_progress(progress, "remap");
  SphereMap fresh;
  try {
    fresh = map_to_sphere(B, o);
  } catch (const Error& e) {
    if (e.code() != ErrorCode::MapFailed && e.code() != ErrorCode::NotCertified) throw;
    return false;
  }
  if (!fresh.certificate.certified) return false;
  out.map = std::move(fresh);
  out.angle_final = out.map.stats.target_angle;
  out.coarse_to_fine = true;
  return true;
}

}  // namespace

RemapResult remap_to_pairs(const Mesh& B, const SphereMap& map_b, const Eigen::MatrixX3d& S_a,
                           const std::vector<VertexPair>& pairs, const RemapOptions& options) {
  const auto t0 = detail::Clock::now();
  const Eigen::Index nb = B.V.rows();
  if (map_b.S.rows() != nb) {
    throw Error(ErrorCode::InvalidArgument, "remap: the map of B has " +
                                                std::to_string(map_b.S.rows()) + " rows for " +
                                                std::to_string(nb) + " vertices");
  }
  if (options.max_iterations < 0 || !(std::isfinite(options.weight) && options.weight > 0)) {
    throw Error(ErrorCode::InvalidArgument,
                "remap: max_iterations must be >= 0 and the weight finite and positive");
  }
  std::vector<bool> seen(static_cast<std::size_t>(nb), false);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const VertexPair& p = pairs[k];
    const std::string where = "remap: pair " + std::to_string(k) + " (" + std::to_string(p.a) +
                              ", " + std::to_string(p.b) + ")";
    if (p.a < 0 || p.a >= S_a.rows() || p.b < 0 || p.b >= nb) {
      throw Error(ErrorCode::InvalidArgument, where + " names a vertex out of range");
    }
    if (seen[static_cast<std::size_t>(p.b)]) {
      throw Error(ErrorCode::InvalidArgument,
                  where + " pairs vertex " + std::to_string(p.b) + " of B a second time");
    }
    if (!(std::isfinite(p.weight) && p.weight > 0)) {
      throw Error(ErrorCode::InvalidArgument,
                  where + " has a weight that is not finite and positive");
    }
    seen[static_cast<std::size_t>(p.b)] = true;
  }

  RemapResult out;
  out.map = map_b;
  Eigen::MatrixX3d& S = out.map.S;
  std::vector<Eigen::Vector3d> from, to;
  std::vector<double> w;
  for (const VertexPair& p : pairs) {
    from.push_back(S.row(p.b).transpose());
    to.push_back(S_a.row(p.a).transpose().normalized());
    w.push_back(p.weight);
  }
  if (pairs.size() >= 2) out.rotation = kabsch(from, to, w);
  S = S * out.rotation.transpose();
  S.rowwise().normalize();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    out.angle_rotated.push_back(angle_between(S.row(pairs[k].b).transpose(), to[k]));
  }

  report_progress(options.progress, "remap", 0, std::to_string(pairs.size()) + " targets");
  std::vector<SphereTarget> targets;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    SphereTarget t;
    t.vertex = pairs[k].b;
    t.position = to[k];
    t.weight = options.weight * pairs[k].weight;
    targets.push_back(t);
  }
  if (options.coarse_to_fine && fresh_map(B, targets, options.progress, out)) {
    out.seconds = detail::seconds_since(t0);
    report_progress(options.progress, "remap", 1);
    return out;
  }
  const Mesh centred = centred_mesh(B);
  OptimiseOptions o;
  o.max_iterations = options.max_iterations;
  o.progress = options.progress;
  o.targets = std::move(targets);
  const EquiarealResult r = optimise_equiareal(centred, S, o);
  out.angle_final = r.target_angle;

  SphereMapStats& stats = out.map.stats;
  stats.objective_final = paper_objective(centred, S, true);
  stats.iterations += r.iterations;
  stats.global_steps += r.global_steps;
  stats.target_angle = r.target_angle;
  stats.targets_pinned = r.targets_pinned;
  out.map.certificate = certify_sphere_map(B.F, S);
  out.map.distortion = map_distortion(centred, S);
  if (!out.map.certificate.certified) {
    throw Error(ErrorCode::NotCertified,
                "the remapped map of B is not certified: " + out.map.certificate.failure);
  }
  out.seconds = detail::seconds_since(t0);
  report_progress(options.progress, "remap", 1);
  return out;
}

RemapResult keep_map(const SphereMap& map_b, const Eigen::MatrixX3d& S_a,
                     const std::vector<VertexPair>& pairs) {
  RemapResult out;
  out.map = map_b;
  for (const VertexPair& p : pairs) {
    out.angle_rotated.push_back(
        angle_between(map_b.S.row(p.b).transpose(), S_a.row(p.a).transpose().normalized()));
  }
  out.angle_final = out.angle_rotated;
  return out;
}

}  // namespace spheremorph
