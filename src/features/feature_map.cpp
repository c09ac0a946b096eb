// feature_map.cpp: the feature stage of the morph (feature_map.h): detect, match, remap, refine.
#include "spheremorph/features/feature_map.h"

#include <omp.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "core/closest_point.h"
#include "core/nearest.h"
#include "core/parallel.h"
#include "core/rotation_fit.h"
#include "core/side_by_side.h"
#include "core/stopwatch.h"
#include "features/geometry.h"
#include "sphere/sphere_rings.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/features/registration.h"
#include "spheremorph/features/spectral.h"
#include "spheremorph/features/sphere_pose.h"

namespace spheremorph {
namespace {

/// The mismatch of feature_map.h: for sampled b, |T(B(b)) − A(a)| with a the vertex of A nearest
/// S_B(b) on the sphere, over √area(A), averaged.
double mismatch(const Mesh& A, const detail::NearestRows& S_a, const Eigen::MatrixX3d& moved_b,
                const Eigen::MatrixX3d& S_b, const std::vector<Eigen::Index>& rows, double root_a) {
  double sum = 0;
  for (const Eigen::Index b : rows) {
    const Eigen::Index a = S_a.nearest(S_b.row(b));
    sum += (moved_b.row(b) - A.V.row(a)).norm();
  }
  return sum / static_cast<double>(std::max<std::size_t>(rows.size(), 1)) / root_a;
}

void check_landmarks(const Mesh& A, const Mesh& B, const std::vector<VertexPair>& landmarks) {
  std::vector<bool> seen_a(static_cast<std::size_t>(A.V.rows()), false),
      seen_b(static_cast<std::size_t>(B.V.rows()), false);
  for (std::size_t k = 0; k < landmarks.size(); ++k) {
    const VertexPair& p = landmarks[k];
    const std::string where = "landmark " + std::to_string(k + 1) + " (" + std::to_string(p.a) +
                              " " + std::to_string(p.b) + ")";
    if (p.a < 0 || p.a >= A.V.rows()) {
      throw Error(ErrorCode::InvalidArgument, where + ": vertex " + std::to_string(p.a) +
                                                  " is not a vertex of A (0 .. " +
                                                  std::to_string(A.V.rows() - 1) + ")");
    }
    if (p.b < 0 || p.b >= B.V.rows()) {
      throw Error(ErrorCode::InvalidArgument, where + ": vertex " + std::to_string(p.b) +
                                                  " is not a vertex of B (0 .. " +
                                                  std::to_string(B.V.rows() - 1) + ")");
    }
    if (seen_a[static_cast<std::size_t>(p.a)] || seen_b[static_cast<std::size_t>(p.b)]) {
      throw Error(ErrorCode::InvalidArgument, where + ": repeats a vertex of an earlier landmark");
    }
    seen_a[static_cast<std::size_t>(p.a)] = seen_b[static_cast<std::size_t>(p.b)] = true;
  }
}

/// The sparse pairs: the feature points' pairs, then the landmarks (weighted; a landmark replaces
/// an automatic pair on its vertex of B). `used_b` marks B's vertices that have a pair.
std::vector<VertexPair> sparse_pairs(const Correspondence& c,
                                     const std::vector<VertexPair>& landmarks,
                                     double landmark_weight, std::vector<bool>& used_b) {
  std::vector<bool> landmark_b(used_b.size(), false);
  for (const VertexPair& p : landmarks) landmark_b[static_cast<std::size_t>(p.b)] = true;
  std::vector<VertexPair> pairs;
  for (const PointPair& p : c.points) {
    const std::size_t b = static_cast<std::size_t>(p.vertex_b);
    if (landmark_b[b] || used_b[b]) continue;
    used_b[b] = true;
    pairs.push_back({p.vertex_a, p.vertex_b, 1.0});
  }
  for (const VertexPair& p : landmarks) {
    pairs.push_back({p.a, p.b, landmark_weight * p.weight});
    used_b[static_cast<std::size_t>(p.b)] = true;
  }
  return pairs;
}

/// Proximity pairs on B placed on A (at `moved_b`): each sampled vertex of B without a pair with
/// its nearest vertex of A, kept when A's vertex has B's vertex back as its nearest within
/// `agree` and their normals agree.
std::vector<VertexPair> proximity_pairs(const Mesh& A, const detail::NearestRows& near_a,
                                        const Mesh& B, const Eigen::MatrixX3d& moved_b,
                                        const std::vector<Eigen::Index>& rows,
                                        const std::vector<bool>& used_b, double agree) {
  const Eigen::MatrixX3d normal_a = detail::area_weighted_normals(A);
  const Eigen::MatrixX3d normal_b = detail::area_weighted_normals(Mesh{moved_b, B.F});
  const detail::NearestRows near_b(moved_b);
  std::vector<VertexPair> pairs;
  for (const Eigen::Index b : rows) {
    if (used_b[static_cast<std::size_t>(b)]) continue;
    const Eigen::Index a = near_a.nearest(moved_b.row(b));
    const Eigen::Index back = near_b.nearest(A.V.row(a));
    if ((moved_b.row(back) - moved_b.row(b)).norm() > agree) continue;
    if (normal_a.row(a).dot(normal_b.row(b)) < 0.5) continue;
    pairs.push_back({static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), 1.0});
  }
  return pairs;
}

/// `pairs` from index `from` on pulled to points of A's surface instead of A's vertices: each
/// one's target the point of A nearest B's vertex at `moved_b` on the faces around its vertex of
/// A, carried onto A's sphere by its barycentric coordinates (normalised). The targets are
/// appended to S_a into `targets`, which the returned pairs index. Several of B's vertices can
/// share a nearest vertex of A (B finer than A, or parts that do not lie on A exactly); pulled to
/// the same point, they leave B's map with a jitter at the scale of A's triangles.
std::vector<VertexPair> at_surface_points(const Mesh& A, const Eigen::MatrixX3d& S_a,
                                          const Eigen::MatrixX3d& moved_b,
                                          std::vector<VertexPair> pairs, std::size_t from,
                                          Eigen::MatrixX3d& targets) {
  const detail::VertexRings rings = detail::vertex_rings(A.F, A.V.rows());  // faces around each
  from = std::min(from, pairs.size());
  targets.resize(S_a.rows() + static_cast<Eigen::Index>(pairs.size() - from), 3);
  targets.topRows(S_a.rows()) = S_a;
#pragma omp parallel for schedule(static)
  for (std::size_t k = from; k < pairs.size(); ++k) {
    const Eigen::Vector3d p = moved_b.row(pairs[k].b).transpose();
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d target = S_a.row(pairs[k].a).transpose();
    const auto a = static_cast<std::size_t>(pairs[k].a);
    for (std::int64_t slot = rings.offset[a]; slot < rings.offset[a + 1]; ++slot) {
      const int f = rings.faces[static_cast<std::size_t>(slot)];
      const detail::TrianglePoint q = detail::closest_point_on_triangle(
          p, A.V.row(A.F(f, 0)).transpose(), A.V.row(A.F(f, 1)).transpose(),
          A.V.row(A.F(f, 2)).transpose());
      const double d = (q.point - p).squaredNorm();
      if (!(d < best)) continue;
      best = d;
      const Eigen::Vector3d s = q.barycentric(0) * S_a.row(A.F(f, 0)).transpose() +
                                q.barycentric(1) * S_a.row(A.F(f, 1)).transpose() +
                                q.barycentric(2) * S_a.row(A.F(f, 2)).transpose();
      if (s.norm() > 0) target = s.normalized();
    }
    const Eigen::Index row = S_a.rows() + static_cast<Eigen::Index>(k - from);
    targets.row(row) = target.transpose();
    pairs[k].a = static_cast<std::int32_t>(row);
  }
  return pairs;
}

/// The turn of B's sphere that carries its landmarks' points nearest their partners' on A's
/// sphere (Kabsch, each landmark weighted alike), into R: when there are at least three and they
/// pin a turn (their correlation of rank 2 or more). Otherwise false.
bool landmark_turn(const Eigen::MatrixX3d& S_a, const Eigen::MatrixX3d& S_b,
                   const std::vector<VertexPair>& landmarks, Eigen::Matrix3d& R) {
  if (landmarks.size() < 3) return false;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (const VertexPair& p : landmarks) H += S_a.row(p.a).transpose() * S_b.row(p.b);
  const Eigen::Vector3d sigma = Eigen::JacobiSVD<Eigen::Matrix3d>(H).singularValues();
  if (!(sigma(1) > 1e-3 * sigma(0))) return false;
  R = detail::rotation_from_correlation(H);
  return true;
}

double mean_angle(const std::vector<double>& angles) {
  double sum = 0;
  for (const double a : angles) sum += a;
  return angles.empty() ? 0 : sum / static_cast<double>(angles.size());
}

/// The spectral correction of feature_map.h (FeatureMapOptions::spectral): pairs of B's sampled
/// vertices (`rows`, those without a sparse pair) with their vertices of A under ZoomOut from the
/// correspondence of `S_b`, B's map after the refining remaps.
std::vector<VertexPair> spectral_pairs(const Mesh& A, const LaplaceBasis& basis_a,
                                       const Eigen::MatrixX3d& S_a, const Mesh& B,
                                       const LaplaceBasis& basis_b, const Eigen::MatrixX3d& S_b,
                                       const std::vector<Eigen::Index>& rows,
                                       const std::vector<bool>& used_b,
                                       const FeatureMapOptions& options, double& shift) {
  const detail::NearestRows sphere_b(S_b), sphere_a(S_a);
  std::vector<std::int32_t> b_of_a(static_cast<std::size_t>(A.V.rows()));
#pragma omp parallel for schedule(static)
  for (Eigen::Index a = 0; a < A.V.rows(); ++a) {
    b_of_a[static_cast<std::size_t>(a)] = static_cast<std::int32_t>(sphere_b.nearest(S_a.row(a)));
  }
  ZoomOutOptions zoom = options.zoomout;
  zoom.k_end = options.spectral_basis;
  const ZoomOutResult z = zoomout(A, basis_a, B, basis_b, std::move(b_of_a), zoom);
  std::vector<Eigen::Index> free_rows;
  std::vector<std::int32_t> seeds;  // each row's partner under the refining remaps
  for (const Eigen::Index b : rows) {
    if (used_b[static_cast<std::size_t>(b)]) continue;
    free_rows.push_back(b);
    seeds.push_back(static_cast<std::int32_t>(sphere_a.nearest(S_b.row(b))));
  }
  const std::vector<std::int32_t> partner = a_of_b(A, basis_a, basis_b, z.C, free_rows, seeds);
  const double agree = options.refine_agree * std::sqrt(detail::moments(B).area);
  const double root_a = std::sqrt(detail::moments(A).area);
  std::vector<VertexPair> pairs;
  shift = 0;
  for (std::size_t i = 0; i < free_rows.size(); ++i) {
    const Eigen::Index b = free_rows[i];
    const std::int32_t a = partner[i];
    const Eigen::Index back = z.b_of_a[static_cast<std::size_t>(a)];
    if ((B.V.row(back) - B.V.row(b)).norm() > agree) continue;
    pairs.push_back({a, static_cast<std::int32_t>(b), 1.0});
    shift += (A.V.row(a) - A.V.row(seeds[i])).norm() / root_a;
  }
  if (!pairs.empty()) shift /= static_cast<double>(pairs.size());
  return pairs;
}

/// The features of A and B into out.a, out.b: side by side when both meshes are large (each
/// detection gives the same result on any number of threads, so only the time changes). A failure
/// of A's detection is reported before one of B's.
void detect_both(const Mesh& A, const Mesh& B, const FeatureMapOptions& options,
                 FeatureMapResult& out) {
  detail::side_by_side(
      std::min(A.V.rows(), B.V.rows()) >= detail::kParallelFeatureVertices &&
          omp_get_max_threads() > 1,
      [&] {
        out.a =
            detect_features(A, options.features, nested_progress(options.progress, "features A"));
      },
      [&] {
        out.b =
            detect_features(B, options.features, nested_progress(options.progress, "features B"));
      });
}

}  // namespace

FeatureMapResult feature_map(const Mesh& A, const SphereMap& map_a, const Mesh& B,
                             const SphereMap& map_b, const FeatureMapOptions& options) {
  check_landmarks(A, B, options.landmarks);
  if (!(options.landmark_weight > 0) || options.refine_rounds < 0 || options.refine_samples < 1 ||
      !(options.refine_agree >= 0) || !(options.refine_fit >= 0) ||
      !(std::isfinite(options.refine_weight) && options.refine_weight > 0) ||
      !(options.pose_fit_max >= 0) || !(options.pose_ambiguity_max >= 0) ||
      options.spectral_basis < 1 || options.spectral_rounds < 0 || options.spectral_passes < 1 ||
      !(std::isfinite(options.spectral_weight) && options.spectral_weight > 0)) {
    throw Error(ErrorCode::InvalidArgument,
                "feature map options: landmark_weight > 0, refine_rounds >= 0, "
                "refine_samples >= 1, refine_agree >= 0, refine_fit >= 0, refine_weight "
                "finite and > 0, pose_fit_max >= 0, pose_ambiguity_max >= 0, spectral_basis >= 1, "
                "spectral_rounds >= 0, spectral_passes >= 1 and spectral_weight "
                "finite and > 0");
  }
  FeatureMapResult out;
  auto t0 = detail::Clock::now();
  if (options.automatic) {
    detect_both(A, B, options, out);
    out.seconds_features = detail::seconds_since(t0);
    t0 = detail::Clock::now();
    report_progress(options.progress, "match", -1);
    out.correspondence = match_features(A, out.a, B, out.b, options.correspondence);
    out.seconds_match = detail::seconds_since(t0);
  }

  std::vector<bool> used_b(static_cast<std::size_t>(B.V.rows()), false);
  out.pairs = sparse_pairs(out.correspondence, options.landmarks, options.landmark_weight, used_b);
  if (out.pairs.empty() && !(options.automatic && options.refine)) {
    out.remap.map = map_b;
    return out;
  }

  RemapOptions remap = options.remap;
  remap.progress = options.progress;
  // The sparse remap (of the paper's pairs, or of the landmarks alone): afresh on a large B.
  remap.coarse_to_fine = options.remap.coarse_to_fine || B.V.rows() > options.fresh_remap_vertices;
  if (!options.automatic) {
    t0 = detail::Clock::now();
    out.remap = remap_to_pairs(B, map_b, map_a.S, out.pairs, remap);
    out.seconds_remap = detail::seconds_since(t0);
    return out;
  }

  // B placed on A: aligned (paper), or registered and bent onto A (auto), and how well it fits.
  t0 = detail::Clock::now();
  const std::vector<Eigen::Index> rows = detail::sample_rows(B.V.rows(), options.refine_samples);
  out.refined_b_to_a = options.refine ? register_similarity(A, B, out.correspondence.b_to_a).b_to_a
                                      : out.correspondence.b_to_a;
  const Similarity& T = out.refined_b_to_a;
  const double root_a = std::sqrt(out.a.area);
  Eigen::MatrixX3d moved_b =
      options.refine ? bend_onto(A, B, T.apply(B.V), options.refine_samples, options.progress)
                     : T.apply(B.V);
  const detail::NearestRows near_a(A.V), sphere_a(map_a.S);
  const auto fit_of = [&](const Eigen::MatrixX3d& X) {
    return 0.5 *
           (detail::mean_nearest_distance(A.V, X, 1000) +
            detail::mean_nearest_distance(X, near_a, 1000)) /
           root_a;
  };
  out.fit = fit_of(moved_b);
  if (options.refine && out.fit > options.refine_fit && options.pose &&
      B.V.rows() <= options.pose_max_vertices) {
    // No similarity lays B on A (a part bent far): pose B through the sphere maps instead, and
    // bend that pose onto A; kept when it fits A well enough for proximity pairs.
    report_progress(options.progress, "pose", -1);
    const auto t_pose = detail::Clock::now();
    SpherePose pose = search_sphere_pose(A, map_a.S, B, map_b.S, options.sphere_pose);
    // A different shape fits several turns about as well, and its bent pose can fit A closely
    // all the same: only an unambiguous turn is a pose, and an ambiguous one is not bent (its
    // fit is the pose's own).
    const bool unambiguous = pose.ambiguity <= options.pose_ambiguity_max;
    out.pose_ambiguity = pose.ambiguity;
    // A bent copy's turn is the landmarks' when three or more pin one: the search follows the
    // maps, and on ground truth 2's bunny it turns 32 degrees from the true pairs' rotation, so
    // every later step keeps a slide of the body (docs/features.md, section Landmarks).
    Eigen::Matrix3d turn;
    out.pose_from_landmarks =
        unambiguous && landmark_turn(map_a.S, map_b.S, options.landmarks, turn);
    if (out.pose_from_landmarks) {
      const int evaluations = pose.evaluations;
      pose = pose_on_spheres(A, map_a.S, B, map_b.S, turn, options.sphere_pose);
      pose.evaluations = evaluations + 1;
    }
    Eigen::MatrixX3d bent;
    if (unambiguous) bent = bend_onto(A, B, pose.X, options.refine_samples, options.progress);
    out.pose_fit = fit_of(unambiguous ? bent : pose.X);
    out.pose_bent = unambiguous;
    out.pose_evaluations = pose.evaluations;
    out.seconds_pose = detail::seconds_since(t_pose);
    if (unambiguous && out.pose_fit < out.fit && out.pose_fit <= options.pose_fit_max) {
      moved_b = std::move(bent);
      out.posed = true;
      // The feature points were paired on the similarity that does not fit: leave them out
      // (paired again on the pose, a third to a half of them were 10-20% of √area off), keep
      // the landmarks.
      std::fill(used_b.begin(), used_b.end(), false);
      out.pairs =
          sparse_pairs(Correspondence{}, options.landmarks, options.landmark_weight, used_b);
    }
  }
  // Proximity pairs are only as good as the fit: on shapes that do not lie on each other after
  // the bend (or the pose), auto keeps the paper's sparse pairs alone.
  out.refined = options.refine && (out.posed || out.fit <= options.refine_fit);
  out.seconds_refine = detail::seconds_since(t0);

  t0 = detail::Clock::now();
  if (out.refined) {
    // The refinement's first remap takes the sparse pairs with the dense ones: a remap to the
    // sparse pairs alone first would cost as much and help it little.
    out.remap.map = map_b;
  } else {
    out.mismatch.push_back(mismatch(A, sphere_a, moved_b, map_b.S, rows, root_a));
    out.remap.map = map_b;
    if (!out.pairs.empty()) out.remap = remap_to_pairs(B, map_b, map_a.S, out.pairs, remap);
  }
  out.mismatch.push_back(mismatch(A, sphere_a, moved_b, out.remap.map.S, rows, root_a));
  out.seconds_remap = detail::seconds_since(t0);
  if (!out.refined) return out;

  t0 = detail::Clock::now();
  // Dense refinement: proximity pairs on the bent shapes, with the sparse pairs, remapped again
  // while the mismatch falls.
  std::vector<VertexPair> all;
  const auto pair_up = [&]() {
    const std::vector<VertexPair> dense =
        proximity_pairs(A, near_a, B, moved_b, rows, used_b, options.refine_agree * root_a);
    out.refine_pairs = static_cast<int>(dense.size());
    all = out.pairs;
    all.insert(all.end(), dense.begin(), dense.end());
  };
  pair_up();
  // A remap is kept only where it helps: B's own map is the first yardstick (B a copy of A lies
  // on A already, and its map is A's: a remap would only move it off).
  double best = out.mismatch.back();
  out.remap = keep_map(map_b, map_a.S, all);
  const int rounds = options.refine_rounds > 0 ? options.refine_rounds : out.posed ? 2 : 1;
  out.refine_rounds = rounds;
  RemapOptions refining = remap;
  refining.weight = options.refine_weight;
  for (int round = 0; round < rounds; ++round) {
    report_progress(options.progress, "refine", static_cast<double>(round) / rounds,
                    std::to_string(all.size()) + " pairs");
    // The first refining remap maps B afresh, coarse to fine, with the pairs at every level: the
    // large moves are made where they are cheap. The later ones start from its map.
    refining.coarse_to_fine = round == 0;
    RemapResult next = remap_to_pairs(B, out.remap.map, map_a.S, all, refining);
    const double m = mismatch(A, sphere_a, moved_b, next.map.S, rows, root_a);
    out.mismatch.push_back(m);
    if (!(m < best)) break;
    const bool small_gain = m > 0.99 * best;
    best = m;
    out.remap = std::move(next);
    if (out.posed) {
      // B posed again from the better correspondence, and paired again: the next mismatch is
      // measured on the new pose, so every round runs.
      if (round + 1 == rounds) break;
      const SpherePose again = pose_on_spheres(A, map_a.S, B, out.remap.map.S,
                                               Eigen::Matrix3d::Identity(), options.sphere_pose);
      moved_b = bend_onto(A, B, again.X, options.refine_samples, options.progress);
      best = std::numeric_limits<double>::infinity();
      pair_up();
    } else if (small_gain) {
      break;
    }
  }
  // A posed B: the pose and its bend slide along A where the bend or the stretch is large, and the
  // proximity pairs with them; the spectral correction follows the shapes' intrinsic geometry.
  if (out.posed && options.spectral &&
      std::max(A.V.rows(), B.V.rows()) <= options.spectral_max_vertices &&
      options.spectral_basis < std::min(A.V.rows(), B.V.rows())) {
    const auto t_spectral = detail::Clock::now();
    report_progress(options.progress, "spectral", -1);
    LaplaceBasis basis_a, basis_b;
    detail::side_by_side(
        omp_get_max_threads() > 1, [&] { basis_a = laplace_basis(A, options.spectral_basis); },
        [&] { basis_b = laplace_basis(B, options.spectral_basis); });
    RemapOptions spectral = refining;
    spectral.weight = options.spectral_weight;
    // Remaps from B's last map while the pairs end closer than the last kept remap's pairs did:
    // a thin part pulled far (a finger) moves about a ring per sweep (the hand's bent partner:
    // 5.2 deg left on its outer fifths after the fresh map, 0.6 after three remaps more). After
    // new pairs the yardstick stays the last remap's, of the pairs before: a remap to the
    // proximity pairs is kept only where it meets them more closely than the spectral pairs were
    // met, so proximity pairs that the corrected map cannot meet do not pull it off. Measured
    // against each remap's own pairs instead (ground truth 2, 2026-12-25): penguin 3.94% against
    // 3.07%, spot 1.92% against 1.82%, max_planck 3.11% against 2.94%, the bunny 10.03% against
    // 10.37%, the hand 1.87% against 1.89%.
    // What the last kept remap was given (for the polish): its pairs, the placed B they were
    // paired on, and whether they were proximity pairs.
    std::vector<VertexPair> kept_pairs;
    Eigen::MatrixX3d kept_b;
    bool kept_proximity = false;
    const auto remap_while_closer = [&](bool proximity) {
      spectral.coarse_to_fine = false;
      double left = mean_angle(out.remap.angle_final);
      for (int round = 0; round < options.spectral_rounds; ++round) {
        RemapResult next = remap_to_pairs(B, out.remap.map, map_a.S, all, spectral);
        const double now = mean_angle(next.angle_final);
        if (!(now < left)) break;
        out.remap = std::move(next);
        kept_pairs = all;
        kept_b = moved_b;
        kept_proximity = proximity;
        const bool small_gain = now > 0.9 * left;
        left = now;
        if (small_gain) break;
      }
    };
    for (int pass = 0; pass < options.spectral_passes; ++pass) {
      double shift = 0;
      const std::vector<VertexPair> dense = spectral_pairs(
          A, basis_a, map_a.S, B, basis_b, out.remap.map.S, rows, used_b, options, shift);
      out.spectral_shift.push_back(shift);
      out.spectral_pairs = static_cast<int>(dense.size());
      all = out.pairs;
      all.insert(all.end(), dense.begin(), dense.end());
      if (pass == 0) {  // the first afresh, coarse to fine
        spectral.coarse_to_fine = true;
        out.remap = remap_to_pairs(B, map_b, map_a.S, all, spectral);
      }
      remap_while_closer(false);
      // B posed again from the corrected correspondence, bent onto A, and paired by proximity
      // there: the spectral pairs place B's parts, the proximity pairs sharpen them.
      const SpherePose again = pose_on_spheres(A, map_a.S, B, out.remap.map.S,
                                               Eigen::Matrix3d::Identity(), options.sphere_pose);
      moved_b = bend_onto(A, B, again.X, options.refine_samples, options.progress);
      pair_up();
      remap_while_closer(true);
    }
    // The polish: the proximity pairs of the last kept remap pulled to points of A's surface, and
    // B remapped once more to them from its last map. Pairs with A's vertices leave a jitter at
    // the scale of A's triangles, which the in-between frames show as crumpling (penguin), and
    // pulled to points the final map's distortion falls (max_planck 0.33 -> 0.06, the true
    // map's) and its error too (docs/features.md). Only here: with point targets from the start,
    // a remap meets its proximity pairs so much more closely that the yardstick above keeps
    // every one and refuses the later spectral remaps (the hand: 1.89% -> 2.08%).
    if (options.spectral_polish && kept_proximity) {
      Eigen::MatrixX3d targets;
      const std::vector<VertexPair> at_points =
          at_surface_points(A, map_a.S, kept_b, kept_pairs, out.pairs.size(), targets);
      // Its angles are to the points (the sparse pairs first, to their vertices, as before).
      spectral.coarse_to_fine = false;
      out.remap = remap_to_pairs(B, out.remap.map, targets, at_points, spectral);
      out.polished = true;
    }
    out.mismatch.push_back(mismatch(A, sphere_a, moved_b, out.remap.map.S, rows, root_a));
    out.spectral = true;
    out.seconds_spectral = detail::seconds_since(t_spectral);
  }
  out.seconds_refine += detail::seconds_since(t0);
  return out;
}

}  // namespace spheremorph
