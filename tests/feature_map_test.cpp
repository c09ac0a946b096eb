// The constrained remap of B and the whole feature stage of the morph (paper §5): pairs meet on
// the sphere, every map certified, bad pairs and landmarks refused, a moved copy morphed onto
// itself.
#include "spheremorph/features/feature_map.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "bent_partner.h"
#include "helpers.h"
#include "spheremorph/features/remap.h"
#include "spheremorph/morph/morph.h"
#include "spheremorph/sphere/sphere_map.h"

using namespace spheremorph;
using namespace spheremorph::test;

namespace {

SphereMapOptions equiareal() {
  SphereMapOptions o;
  o.objective = SphereObjective::Equiareal;
  return o;
}

Mesh moved_copy(const Mesh& m, const Eigen::Matrix3d& R, double scale, const Eigen::Vector3d& t) {
  Mesh c = m;
  c.V = ((m.V * R.transpose()) * scale).rowwise() + t.transpose();
  return c;
}

double degrees(double radians) { return radians * 180 / std::numbers::pi; }

}  // namespace

TEST(Remap, TurnsAndBendsBsMapSoThatPairedVerticesMeetTheirPartners) {
  const Mesh a = usable_mesh("spot.obj");
  const SphereMap map_a = map_to_sphere(a, equiareal());
  // B is A itself with its map turned by 80 degrees; ten pairs: five vertices paired with
  // themselves (they fix the turn), five moved onto a neighbour's position (a bend of an edge).
  SphereMap map_b = map_a;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  map_b.S = map_a.S * R.transpose();
  map_b.S.rowwise().normalize();
  std::vector<VertexPair> pairs;
  for (int k = 0; k < 5; ++k) pairs.push_back({k * 580, k * 580, 1.0});
  for (int k = 0; k < 5; ++k) {
    const Eigen::Index f = k * 1100 + 3;
    pairs.push_back({a.F(f, 1), a.F(f, 0), 1.0});
  }
  const RemapResult r = remap_to_pairs(a, map_b, map_a.S, pairs);
  ASSERT_TRUE(r.map.certificate.certified) << r.map.certificate.failure;
  ASSERT_EQ(r.angle_final.size(), pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_LT(degrees(r.angle_final[k]), 0.5 * degrees(r.angle_rotated[k]) + 0.5) << "pair " << k;
  }
  // The rotation undid R, up to the bends.
  EXPECT_LT((r.rotation * R - Eigen::Matrix3d::Identity()).norm(), 0.05);
  EXPECT_LT(r.map.distortion.area_log2_median_abs, 0.2);
}

TEST(Remap, CoarseToFineMapsBAfreshAndReachesPairsFarFromItsMap) {
  // B is spot with its paper-objective map turned by 80 degrees; 10% of its vertices are paired
  // with themselves on spot's equiareal map, which is far from that map almost everywhere. Until
  // the whole-mesh step held back only the corners of the faces it would fold (2026-12-24), the
  // sweeps from B's map were left further from these pairs than the fresh map; now both reach
  // them (0.094 and 0.112 degrees on average), so the test asserts that each does.
  const Mesh a = usable_mesh("spot.obj");
  const SphereMap map_a = map_to_sphere(a, equiareal());
  SphereMap map_b = map_to_sphere(a);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  map_b.S = (map_b.S * R.transpose()).eval();
  map_b.S.rowwise().normalize();
  std::vector<VertexPair> pairs;
  for (std::int32_t v = 0; v < a.V.rows(); v += 10) pairs.push_back({v, v, 1.0});
  RemapOptions o;
  o.weight = 2;
  const RemapResult sweeps = remap_to_pairs(a, map_b, map_a.S, pairs, o);
  o.coarse_to_fine = true;
  const RemapResult fresh = remap_to_pairs(a, map_b, map_a.S, pairs, o);
  ASSERT_TRUE(fresh.coarse_to_fine);
  EXPECT_FALSE(sweeps.coarse_to_fine);
  ASSERT_TRUE(fresh.map.certificate.certified) << fresh.map.certificate.failure;
  ASSERT_EQ(fresh.angle_final.size(), pairs.size());
  const auto mean_degrees = [](const std::vector<double>& x) {
    double s = 0;
    for (const double v : x) s += v;
    return degrees(s / static_cast<double>(x.size()));
  };
  std::printf(
      "mean angle left: %.3f deg coarse to fine, %.3f deg from B's map (%.2f after "
      "the rotation)\n",
      mean_degrees(fresh.angle_final), mean_degrees(sweeps.angle_final),
      mean_degrees(sweeps.angle_rotated));
  EXPECT_LT(mean_degrees(fresh.angle_final), 1.0);
  EXPECT_LT(mean_degrees(sweeps.angle_final), 1.0);
  EXPECT_LT(fresh.map.distortion.area_log2_median_abs, 0.2);
  // The rotation still says what B's map alone would have been turned by.
  EXPECT_LT((fresh.rotation * R - Eigen::Matrix3d::Identity()).norm(), 0.3);
}

TEST(Remap, CoarseToFineCarriesSparsePairsOntoTheCoarseLevels) {
  // Eight pairs only, as the paper's feature points are few: A is spot, B its bent partner
  // (vertex i of one is vertex i of the other), each pair a vertex and its partner. None of the
  // eight is a vertex of the coarsest levels; each level carries them to its vertex nearest them
  // (sphere_map.cpp), so the fresh map pulls them from the coarsest level on.
  const Mesh a = usable_mesh("spot.obj");
  const Mesh b = bent_partner(a, 21, 40, false);
  const SphereMap map_a = map_to_sphere(a, equiareal());
  const SphereMap map_b = map_to_sphere(b, equiareal());
  std::vector<VertexPair> pairs;
  for (std::int32_t k = 0; k < 8; ++k) pairs.push_back({k * 361 + 7, k * 361 + 7, 1.0});
  RemapOptions o;
  o.coarse_to_fine = true;
  const RemapResult fresh = remap_to_pairs(b, map_b, map_a.S, pairs, o);
  ASSERT_TRUE(fresh.coarse_to_fine);
  ASSERT_TRUE(fresh.map.certificate.certified) << fresh.map.certificate.failure;
  double worst = 0, mean = 0, rotated = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    worst = std::max(worst, degrees(fresh.angle_final[k]));
    mean += degrees(fresh.angle_final[k]) / static_cast<double>(pairs.size());
    rotated = std::max(rotated, degrees(fresh.angle_rotated[k]));
  }
  std::printf(
      "sparse pairs, coarse to fine: %.2f deg left on average, %.2f at most (%.2f after "
      "the rotation)\n",
      mean, worst, rotated);
  // Measured 2026-12-24: 1.06 on average, 4.32 at most; without the carrying 4.15 and 8.70.
  EXPECT_LT(mean, 2.0);
  EXPECT_LT(worst, 6.0);
  EXPECT_LT(fresh.map.distortion.area_log2_median_abs, 0.2);
}

TEST(Remap, RefusesPairsOutOfRangeRepeatedOrBadlyWeighted) {
  const Mesh a = icosphere(2);
  const SphereMap map = map_to_sphere(a, equiareal());
  const auto code = [&](std::vector<VertexPair> pairs) {
    return thrown_error([&] { remap_to_pairs(a, map, map.S, pairs); }).code();
  };
  EXPECT_EQ(code({{0, -1, 1}}), ErrorCode::InvalidArgument);
  EXPECT_EQ(code({{static_cast<std::int32_t>(a.V.rows()), 0, 1}}), ErrorCode::InvalidArgument);
  EXPECT_EQ(code({{0, 3, 1}, {1, 3, 1}}), ErrorCode::InvalidArgument);
  EXPECT_EQ(code({{0, 3, 0}}), ErrorCode::InvalidArgument);
  EXPECT_EQ(code({{0, 3, std::nan("")}}), ErrorCode::InvalidArgument);
}

TEST(FeatureMap, LandmarksAloneRemapBAndEveryPairReportsItsAngle) {
  const Mesh a = usable_mesh("spot.obj");
  const Mesh b = moved_copy(a, Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                            2.5, Eigen::Vector3d(1, 2, 3));
  const SphereMap map_a = map_to_sphere(a, equiareal()), map_b = map_to_sphere(b, equiareal());
  FeatureMapOptions o;
  o.automatic = false;
  for (int k = 0; k < 6; ++k) o.landmarks.push_back({k * 480 + 11, k * 480 + 11, 1.0});
  const FeatureMapResult r = feature_map(a, map_a, b, map_b, o);
  ASSERT_EQ(r.pairs.size(), o.landmarks.size());
  EXPECT_TRUE(r.remap.map.certificate.certified);
  ASSERT_EQ(r.remap.angle_final.size(), r.pairs.size());
  for (std::size_t k = 0; k < r.pairs.size(); ++k) {
    EXPECT_LT(degrees(r.remap.angle_final[k]), 1.0) << "landmark " << k;
  }
  EXPECT_TRUE(r.mismatch.empty());       // no alignment without features
  EXPECT_FALSE(r.remap.coarse_to_fine);  // B is small: the sweeps from its map
}

TEST(FeatureMap, TheSparseRemapOfALargeBMapsItAfresh) {
  // fresh_remap_vertices stands in for a B of a million vertices: over it, the sparse remap
  // (here the landmarks alone; the paper's pairs take the same path) maps B afresh.
  const Mesh a = usable_mesh("spot.obj");
  const Mesh b = bent_partner(a, 22, 30, false);
  const SphereMap map_a = map_to_sphere(a, equiareal()), map_b = map_to_sphere(b, equiareal());
  FeatureMapOptions o;
  o.automatic = false;
  for (int k = 0; k < 6; ++k) o.landmarks.push_back({k * 480 + 11, k * 480 + 11, 1.0});
  o.fresh_remap_vertices = b.V.rows() - 1;
  const FeatureMapResult r = feature_map(a, map_a, b, map_b, o);
  EXPECT_TRUE(r.remap.coarse_to_fine);
  EXPECT_TRUE(r.remap.map.certificate.certified);
  ASSERT_EQ(r.remap.angle_final.size(), r.pairs.size());
  for (std::size_t k = 0; k < r.pairs.size(); ++k) {
    EXPECT_LT(degrees(r.remap.angle_final[k]), 0.5 * degrees(r.remap.angle_rotated[k]) + 1.0)
        << "landmark " << k;
  }
}

TEST(FeatureMap, RefusesLandmarksOutOfRangeOrRepeatedNamingThem) {
  const Mesh a = icosphere(2);
  const SphereMap map = map_to_sphere(a, equiareal());
  FeatureMapOptions o;
  o.automatic = false;
  o.landmarks = {{0, 1, 1}, {2, 1, 1}};
  const Error repeated = thrown_error([&] { feature_map(a, map, a, map, o); });
  EXPECT_EQ(repeated.code(), ErrorCode::InvalidArgument);
  EXPECT_NE(std::string(repeated.what()).find("landmark 2"), std::string::npos) << repeated.what();
  o.landmarks = {{0, 1, 1}, {5, static_cast<std::int32_t>(a.V.rows()), 1}};
  const Error range = thrown_error([&] { feature_map(a, map, a, map, o); });
  EXPECT_NE(std::string(range.what()).find("not a vertex of B"), std::string::npos) << range.what();
}

TEST(FeatureMap, RefineRoundsBoundTheRefiningRemapsAndTheirWeightMustBePositive) {
  const Mesh a = usable_mesh("spot_small.obj");
  const Mesh b = moved_copy(a, Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                            2.0, Eigen::Vector3d(1, 0, -3));
  const SphereMap map_a = map_to_sphere(a, equiareal()), map_b = map_to_sphere(b, equiareal());
  FeatureMapOptions o;
  for (const int rounds : {1, 3}) {
    o.refine_rounds = rounds;
    const FeatureMapResult r = feature_map(a, map_a, b, map_b, o);
    ASSERT_TRUE(r.refined);  // a moved copy fits after the registration
    // The mismatch before any remap, then one per refining remap.
    EXPECT_GE(r.mismatch.size(), 2u) << rounds;
    EXPECT_LE(r.mismatch.size(), static_cast<std::size_t>(rounds) + 1) << rounds;
    EXPECT_TRUE(r.remap.map.certificate.certified);
  }
  for (const double w : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    o.refine_weight = w;
    const Error e = thrown_error([&] { feature_map(a, map_a, b, map_b, o); });
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << w;
    EXPECT_NE(std::string(e.what()).find("refine_weight"), std::string::npos) << e.what();
  }
}

// A different shape: no similarity lays bunny_small on spot_small, so B is posed, but several
// turns fit about as well; such a pose is not bent (it would not be kept whatever its fit).
TEST(FeatureMap, AnAmbiguousPoseIsNeitherBentNorKept) {
  const Mesh a = usable_mesh("spot_small.obj"), b = usable_mesh("bunny_small.obj");
  const SphereMap map_a = map_to_sphere(a, equiareal()), map_b = map_to_sphere(b, equiareal());
  // With landmarks too: they turn a pose only where the search found one turn clearly best.
  FeatureMapOptions o;
  o.landmarks = {{0, 0, 1.0}, {100, 200, 1.0}, {300, 50, 1.0}, {500, 400, 1.0}};
  const FeatureMapResult r = feature_map(a, map_a, b, map_b, o);
  std::printf("fit %.4f, pose fit %.4f, ambiguity %.3f, %d poses\n", r.fit, r.pose_fit,
              r.pose_ambiguity, r.pose_evaluations);
  EXPECT_FALSE(r.pose_from_landmarks);
  EXPECT_GT(r.pose_evaluations, 0);  // tried
  EXPECT_GT(r.pose_ambiguity, FeatureMapOptions{}.pose_ambiguity_max);
  EXPECT_FALSE(r.pose_bent);
  EXPECT_FALSE(r.posed);
  EXPECT_GT(r.pose_fit, 0);  // the unbent pose's
}

/// The ground-truth error of a morph of meshes whose first n vertices correspond: for each of
/// them, where it lands at t = 1 against B's vertex, over √area(B): mean, median and p90.
struct GroundTruthError {
  double mean = 0, median = 0, p90 = 0, max = 0;
  /// The map A -> B at t = 1 over A's faces: the area-weighted mean of (log s1)^2 + (log s2)^2,
  /// s1 and s2 the singular values of each face's map onto its image, B scaled to A's area.
  double distortion = 0;
};

/// GroundTruthError::distortion, from the image on B of each vertex of A.
double map_distortion(const Mesh& a, const Eigen::MatrixX3d& image, double area_a, double area_b) {
  const double scale = std::sqrt(area_a / area_b);
  double sum = 0, weight = 0;
  for (Eigen::Index f = 0; f < a.F.rows(); ++f) {
    const Eigen::Vector3d p0 = a.V.row(a.F(f, 0)), e1 = a.V.row(a.F(f, 1)).transpose() - p0,
                          e2 = a.V.row(a.F(f, 2)).transpose() - p0;
    const Eigen::Vector3d n = e1.cross(e2);
    const double area = 0.5 * n.norm();
    if (!(area > 0)) continue;
    const Eigen::Vector3d u = e1.normalized(), w = n.normalized().cross(u);
    Eigen::Matrix2d P;  // the face's edges in its own plane
    P << e1.dot(u), e2.dot(u), e1.dot(w), e2.dot(w);
    Eigen::Matrix<double, 3, 2> Q;  // their images
    Q.col(0) = scale * (image.row(a.F(f, 1)) - image.row(a.F(f, 0))).transpose();
    Q.col(1) = scale * (image.row(a.F(f, 2)) - image.row(a.F(f, 0))).transpose();
    const Eigen::Vector2d s =
        Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>>(Q * P.inverse()).singularValues();
    const double l1 = std::log(std::max(s(0), 1e-9)), l2 = std::log(std::max(s(1), 1e-9));
    sum += area * (l1 * l1 + l2 * l2);
    weight += area;
  }
  return sum / weight;
}

GroundTruthError ground_truth_error(const Mesh& a, const Mesh& b, FeatureMode mode,
                                    FeatureMapResult* features = nullptr,
                                    std::int64_t pose_max_vertices = 250000, bool spectral = true,
                                    const std::vector<VertexPair>& landmarks = {},
                                    bool polish = true) {
  MorphOptions o;
  o.features = mode;
  o.map = equiareal();
  o.feature_map.pose_max_vertices = pose_max_vertices;
  o.feature_map.spectral = spectral;
  o.feature_map.spectral_polish = polish;
  o.feature_map.landmarks = landmarks;
  const MorphResult m = morph_meshes(a, b, o);
  if (features != nullptr) *features = m.features;
  EXPECT_TRUE(m.invariants.ok);
  EXPECT_TRUE(m.map_b.certificate.certified);
  const double area = surface_area(b);
  const MergedMesh& g = m.overlay.merged;
  std::vector<double> e;
  e.reserve(static_cast<std::size_t>(a.V.rows()));
  Eigen::MatrixX3d image = Eigen::MatrixX3d::Zero(a.V.rows(), 3);
  for (Eigen::Index v = 0; v < g.vertex_count(); ++v) {
    const MergedOrigin k = g.origin[static_cast<std::size_t>(v)];
    if (k != MergedOrigin::VertexA && k != MergedOrigin::VertexAB) continue;
    e.push_back((g.PB.row(v) - b.V.row(g.source(v, 0))).norm() / std::sqrt(area));
    image.row(g.source(v, 0)) = g.PB.row(v);
  }
  EXPECT_EQ(static_cast<Eigen::Index>(e.size()), a.V.rows());  // every vertex of A is merged
  std::sort(e.begin(), e.end());
  GroundTruthError r;
  for (const double x : e) r.mean += x / static_cast<double>(e.size());
  r.median = e[e.size() / 2];
  r.p90 = e[e.size() * 9 / 10];
  r.max = e.back();
  r.distortion = map_distortion(a, image, surface_area(a), area);
  return r;
}

/// A morph of a mesh into a moved and rescaled copy of itself, features on: each vertex of A
/// must reach its own copy at t = 1.
GroundTruthError self_copy_error(FeatureMode mode) {
  const Mesh a = usable_mesh("spot.obj");
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
  const Mesh b = moved_copy(a, R, 0.37, Eigen::Vector3d(4, -7, 2));
  return ground_truth_error(a, b, mode);
}

TEST(FeatureMorph, AMovedAndRescaledCopyMorphsEveryVertexOntoItsOwnCopy) {
  const GroundTruthError on = self_copy_error(FeatureMode::Auto);
  std::printf("auto: mean %.2e, max %.2e of sqrt(area)\n", on.mean, on.max);
  EXPECT_LT(on.mean, 2e-3);
  EXPECT_LT(on.max, 0.05);
  const GroundTruthError off = self_copy_error(FeatureMode::Off);
  std::printf("off: mean %.3f\n", off.mean);
  EXPECT_GT(off.mean, 10 * on.mean);  // without features the copy lands elsewhere
}

TEST(FeatureMorphGroundTruth, HumanManToHumanWomanWithAutoFeaturesIsWithinThreePercent) {
  // Same connectivity: vertex i of one is vertex i of the other.
  const Mesh a = usable_mesh("human_man.obj"), b = usable_mesh("human_woman.obj");
  const GroundTruthError e = ground_truth_error(a, b, FeatureMode::Auto);
  std::printf("human pair, auto: mean %.4f, median %.4f, p90 %.4f of sqrt(area)\n", e.mean,
              e.median, e.p90);
  EXPECT_LE(e.mean, 0.03);  // issue 11's target (features off: about 0.124)
  // The coarse-to-fine remap of the refinement: 0.65% (remaps from B's map alone: 1.17%).
  EXPECT_LE(e.mean, 0.01);
}

TEST(FeatureMorphGroundTruth, ABentPartnerIsPosedThroughTheSphereMapsAndLandsNearItsTruth) {
  // spot bent by 40 degrees at its ends, stretched, bulged and moved (ground truth 2 without the
  // subdivision): no similarity lays it on spot, so auto poses it through the sphere maps.
  const Mesh a = usable_mesh("spot.obj"), b = bent_partner(a, 12, 40, false);
  FeatureMapResult posed, unposed, proximity;
  const GroundTruthError on = ground_truth_error(a, b, FeatureMode::Auto, &posed);
  // Without the pose: B over the size up to which it is posed.
  const GroundTruthError without =
      ground_truth_error(a, b, FeatureMode::Auto, &unposed, b.V.rows() - 1);
  // Without the spectral correction: the proximity pairs of the posed and bent B alone.
  const GroundTruthError alone =
      ground_truth_error(a, b, FeatureMode::Auto, &proximity, 250000, false);
  std::printf(
      "bent spot, auto: mean %.4f, median %.4f, p90 %.4f (fit %.4f, posed %.4f); "
      "without the pose %.4f, without the spectral correction %.4f\n",
      on.mean, on.median, on.p90, posed.fit, posed.pose_fit, without.mean, alone.mean);
  EXPECT_TRUE(posed.spectral);
  EXPECT_EQ(posed.spectral_shift.size(), 3u);  // FeatureMapOptions::spectral_passes
  EXPECT_GT(posed.spectral_pairs, 1000);
  EXPECT_FALSE(proximity.spectral);
  EXPECT_FALSE(unposed.spectral);
  EXPECT_LT(on.mean, alone.mean);
  EXPECT_GT(posed.fit, 0.01);  // the similarity and its bend leave an end off
  EXPECT_TRUE(posed.posed);
  EXPECT_TRUE(posed.refined);
  EXPECT_LE(posed.pose_fit, 0.01);
  EXPECT_LE(posed.pose_ambiguity, 0.85);  // one clearly best turn
  EXPECT_TRUE(posed.pose_bent);
  EXPECT_FALSE(unposed.posed);
  EXPECT_FALSE(unposed.refined);
  EXPECT_EQ(unposed.pose_evaluations, 0);  // not tried
  // Measured 2026-12-25: 1.56% (3.03% without the spectral correction, 21.7% without the pose).
  EXPECT_LT(on.mean, 0.025);
  EXPECT_GT(without.mean, 2 * on.mean);
}

/// `count` vertices of `m` spread over it (farthest points, from vertex 0, which is left out), each
/// paired with the same vertex of its ground-truth partner.
static std::vector<VertexPair> spread_landmarks(const Mesh& m, int count) {
  std::vector<VertexPair> out;
  Eigen::VectorXd gap = (m.V.rowwise() - m.V.row(0)).rowwise().norm();
  for (int k = 0; k < count; ++k) {
    Eigen::Index far = 0;
    gap.maxCoeff(&far);
    out.push_back({static_cast<std::int32_t>(far), static_cast<std::int32_t>(far), 1.0});
    gap = gap.cwiseMin((m.V.rowwise() - m.V.row(far)).rowwise().norm());
  }
  return out;
}

TEST(FeatureMorphGroundTruth, LandmarksTurnABentPartnersPose) {
  // bunny_small bent by 50 degrees (ground truth 2's partner): the search turns its sphere 32
  // degrees from the true pairs' rotation, following the maps; twelve true landmarks turn it
  // instead.
  const Mesh a = usable_mesh("bunny_small.obj"), b = bent_partner(a, 11, 50, true);
  FeatureMapResult searched, turned;
  const GroundTruthError without = ground_truth_error(a, b, FeatureMode::Auto, &searched);
  const GroundTruthError with =
      ground_truth_error(a, b, FeatureMode::Auto, &turned, 250000, true, spread_landmarks(a, 12));
  std::printf("bent bunny, auto: mean %.4f (ambiguity %.3f); with 12 landmarks %.4f\n",
              without.mean, searched.pose_ambiguity, with.mean);
  EXPECT_TRUE(searched.posed);
  EXPECT_FALSE(searched.pose_from_landmarks);
  EXPECT_GT(searched.pose_ambiguity, 0);
  EXPECT_TRUE(turned.posed);
  EXPECT_TRUE(turned.pose_from_landmarks);
  EXPECT_EQ(turned.pose_ambiguity, searched.pose_ambiguity);  // the search decides whether
  EXPECT_EQ(turned.pairs.size(), 12u);  // the landmarks alone: the posed stage drops the rest
  // Measured 2026-12-25: 10.37% searched, 5.75% turned by the landmarks.
  EXPECT_LT(with.mean, 0.6 * without.mean);
}

TEST(FeatureMorphGroundTruth, ThePolishTakesTheJitterOutOfABentPartnersMap) {
  // bunny_small's bent partner is subdivided (four times its vertices): pairs with A's nearest
  // vertices pull several of B's vertices to one point, and the polish pulls them to points of
  // A's surface instead.
  const Mesh a = usable_mesh("bunny_small.obj"), b = bent_partner(a, 11, 50, true);
  FeatureMapResult polished, rough;
  const GroundTruthError with = ground_truth_error(a, b, FeatureMode::Auto, &polished);
  const GroundTruthError without =
      ground_truth_error(a, b, FeatureMode::Auto, &rough, 250000, true, {}, false);
  std::printf("bent bunny: polished distortion %.4f, mean %.4f; unpolished %.4f, %.4f\n",
              with.distortion, with.mean, without.distortion, without.mean);
  EXPECT_TRUE(polished.polished);
  EXPECT_FALSE(rough.polished);
  // Measured 2026-12-25: distortion 0.221 against 0.345, mean 10.36% against 10.37%.
  EXPECT_LT(with.distortion, 0.8 * without.distortion);
  EXPECT_LE(with.mean, without.mean + 0.002);
}
