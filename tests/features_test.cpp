// The feature stage (paper §5): concavity intensity against shapes with known answers, the heat
// geodesic against the sphere's distances, regions, graph and points on real meshes.
#include "spheremorph/features/features.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <set>
#include <vector>

#include "core/nearest.h"
#include "core/parallel.h"
#include "helpers.h"
#include "spheremorph/features/geodesic.h"

using namespace spheremorph;
using namespace spheremorph::test;

namespace {

/// The icosphere pushed radially onto the surface of the cube [-1, 1]^3: every vertex on a convex
/// surface, whole planar patches on the cube's faces.
Mesh cubed_sphere(int levels) {
  Mesh m = icosphere(levels);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) m.V.row(v) /= m.V.row(v).cwiseAbs().maxCoeff();
  return m;
}

constexpr double kDentRadius = 0.5, kDentDepth = 0.2;

/// The depth of the spherical dent (radius kDentRadius, depth kDentDepth at the centre) at
/// distance r from the top face's centre.
double dent_depth(double r) {
  const double rho = (kDentRadius * kDentRadius + kDentDepth * kDentDepth) / (2 * kDentDepth);
  return std::sqrt(rho * rho - r * r) - std::sqrt(rho * rho - kDentRadius * kDentRadius);
}

/// cubed_sphere with a spherical dent in the middle of its top face (z = 1).
Mesh dented_cube(int levels) {
  Mesh m = cubed_sphere(levels);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double r = std::hypot(m.V(v, 0), m.V(v, 1));
    if (m.V(v, 2) == 1.0 && r < kDentRadius) m.V(v, 2) = 1.0 - dent_depth(r);
  }
  return m;
}

}  // namespace

TEST(Concavity, IsExactlyZeroOnAConvexMeshWhoseVerticesAreAllOnTheHull) {
  const Mesh m = icosphere(3);
  const Concavity c = concavity_intensity(m);
  ASSERT_EQ(c.intensity.size(), m.V.rows());
  EXPECT_EQ(c.intensity.maxCoeff(), 0.0);
  EXPECT_EQ(c.hull_vertices, m.V.rows());
}

TEST(Concavity, IsZeroToRoundingOnPlanarPatchesOfAConvexSurface) {
  const Mesh m = cubed_sphere(4);
  const Concavity c = concavity_intensity(m);
  EXPECT_LT(c.intensity.maxCoeff(), 1e-12);
  EXPECT_GE(c.intensity.minCoeff(), 0.0);
  EXPECT_LT(c.hull_vertices, m.V.rows());  // the faces' inner vertices are not hull vertices
}

TEST(Concavity, MeasuresTheDepthOfASphericalDentInACube) {
  const Mesh m = dented_cube(5);
  const Concavity c = concavity_intensity(m);
  int dented = 0;
  double deepest = 0;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double r = std::hypot(m.V(v, 0), m.V(v, 1));
    if (m.V(v, 2) < 1.0 && m.V(v, 2) > 0.5 && r < kDentRadius) {
      ++dented;
      EXPECT_NEAR(c.intensity[v], dent_depth(r), 1e-12) << "vertex " << v;
      deepest = std::max(deepest, c.intensity[v]);
    } else {
      EXPECT_LT(c.intensity[v], 1e-12) << "vertex " << v << " is on the cube";
    }
  }
  EXPECT_GT(dented, 50);
  // The vertex nearest the dent's centre is within one edge of it.
  EXPECT_GT(deepest, dent_depth(0.05));
}

TEST(Concavity, IsInvariantUnderRigidMotionAndScalesWithTheMesh) {
  const Mesh m = usable_mesh("spot.obj");
  const Concavity c = concavity_intensity(m);
  Mesh moved = m;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  moved.V = ((m.V * R.transpose()) * 3.0).rowwise() + Eigen::RowVector3d(5, -2, 1);
  const Concavity d = concavity_intensity(moved);
  EXPECT_LT((d.intensity / 3.0 - c.intensity).cwiseAbs().maxCoeff(), 1e-9 * c.intensity.maxCoeff());
  EXPECT_GT(c.intensity.maxCoeff(), 0.05);  // spot has deep concavities (neck, between the legs)
}

TEST(Concavity, RefusesTooFewVertices) {
  Mesh m;
  m.V.resize(3, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  EXPECT_EQ(thrown_error([&] { concavity_intensity(m); }).code(), ErrorCode::InvalidArgument);
}

TEST(HeatGeodesic, MatchesTheSpheresGreatCircleDistances) {
  const Mesh m = icosphere(5);  // 10242 vertices, edges of about 0.02
  const HeatGeodesic heat(m);
  for (const std::int32_t source : {0, 17, 5000}) {
    const Eigen::VectorXd d = heat.distances(source);
    double sum = 0, worst = 0;
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
      const double exact = std::acos(std::clamp(m.V.row(v).dot(m.V.row(source)), -1.0, 1.0));
      const double err = std::abs(d[v] - exact);
      sum += err;
      worst = std::max(worst, err);
    }
    const double mean = sum / static_cast<double>(m.V.rows());
    std::printf("source %d: mean error %.4f, max %.4f (of pi)\n", source, mean / std::numbers::pi,
                worst / std::numbers::pi);
    EXPECT_EQ(d[source], 0.0);
    EXPECT_LT(mean, 0.006 * std::numbers::pi);
    EXPECT_LT(worst, 0.015 * std::numbers::pi);
  }
}

/// A closed tube along x: `rings` rings of 8 vertices, radius 1, one unit apart, and a cap vertex
/// at each end one unit beyond the last ring.
Mesh long_tube(int rings) {
  constexpr int k = 8;
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(rings) * k + 2, 3);
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < k; ++j) {
      const double a = 2 * std::numbers::pi * j / k;
      m.V.row(i * k + j) << i, std::cos(a), std::sin(a);
    }
  const int first = rings * k, last = first + 1;
  m.V.row(first) << -1, 0, 0;
  m.V.row(last) << rings, 0, 0;
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < k; ++j) {
      const int a = i * k + j, b = i * k + (j + 1) % k, c = a + k, d = b + k;
      f.emplace_back(a, b, d);
      f.emplace_back(a, d, c);
    }
  for (int j = 0; j < k; ++j) {
    f.emplace_back(first, (j + 1) % k, j);
    f.emplace_back(last, (rings - 1) * k + j, (rings - 1) * k + (j + 1) % k);
  }
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = f[i];
  return m;
}

// The heat of the method's one step decays like exp(-d / √t); with √t the mean edge it underflows
// about 700 edges from the source, and the distances beyond are lost. A tube 3000 edges long
// (24k vertices) is far enough: every ring's distance from the cap must grow with the ring.
TEST(HeatGeodesic, StaysRightThousandsOfEdgesFromTheSource) {
  const int rings = 3000;
  const Mesh m = long_tube(rings);
  const Eigen::VectorXd d = HeatGeodesic(m).distances(rings * 8);  // the cap at x = -1
  double worst = 0;
  for (int i = 500; i < rings; i += 50) {
    // On the polyhedral tube the exact distance lies between x + 1 (straight along the tube)
    // and x + √2 (cap to ring 0, then along a ridge).
    const double x = i, got = d[i * 8];
    const double miss = got < x + 1                ? x + 1 - got
                        : got > x + std::sqrt(2.0) ? got - x - std::sqrt(2.0)
                                                   : 0;
    worst = std::max(worst, miss / (x + 1));
  }
  std::printf("tube of %d rings: worst relative miss %.4f, at the far end %.1f (exact %d..%.1f)\n",
              rings, worst, d[(rings - 1) * 8], rings, rings - 1 + std::sqrt(2.0));
  EXPECT_LT(worst, 0.02);
}

// The horse (48k vertices) has its two factorisations made side by side (core/parallel.h): the
// distances are the same bits on one thread.
TEST(HeatGeodesic, AreTheSameOnOneThreadAndOnTwo) {
  const Mesh horse = usable_mesh("horse.ply");
  ASSERT_GE(horse.V.rows(), detail::kParallelFactorVertices);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Eigen::VectorXd one = HeatGeodesic(horse).distances(1234);
  omp_set_num_threads(2);
  const Eigen::VectorXd two = HeatGeodesic(horse).distances(1234);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.size(), horse.V.rows());
  EXPECT_GT(one.maxCoeff(), 0);
  EXPECT_EQ((one - two).cwiseAbs().maxCoeff(), 0.0);
}

// The k-d tree answers what a brute-force search answers: the nearest distance, and the
// same row wherever the nearest is unique (here 2000 random points, 500 of them repeated).
TEST(NearestRows, AgreesWithABruteForceSearch) {
  std::srand(7);
  Eigen::MatrixX3d P = Eigen::MatrixX3d::Random(2500, 3);
  P.bottomRows(500) = P.topRows(500);
  const detail::NearestRows index(P);
  int same_row = 0;
  for (int q = 0; q < 1000; ++q) {
    const Eigen::RowVector3d p = 1.2 * Eigen::RowVector3d::Random();
    Eigen::Index brute = 0;
    const double best = (P.rowwise() - p).rowwise().squaredNorm().minCoeff(&brute);
    double d2 = -1;
    const Eigen::Index row = index.nearest(p, &d2);
    ASSERT_NEAR(d2, best, 1e-14 * best);  // the same sum, perhaps in another order
    ASSERT_NEAR((P.row(row) - p).squaredNorm(), best, 1e-14 * best);
    if (row == brute || P.row(row) == P.row(brute)) ++same_row;
  }
  EXPECT_EQ(same_row, 1000);
  EXPECT_EQ(index.nearest(P.row(1717)), 1717);  // a point of the set is its own nearest
}

TEST(HeatGeodesic, RefusesASourceThatIsNotAVertex) {
  const Mesh m = icosphere(1);
  const HeatGeodesic heat(m);
  EXPECT_EQ(thrown_error([&] { heat.distances(-1); }).code(), ErrorCode::InvalidArgument);
  EXPECT_EQ(thrown_error([&] { heat.distances(static_cast<std::int32_t>(m.V.rows())); }).code(),
            ErrorCode::InvalidArgument);
}

TEST(FeatureRegions, TheBaseBodyAndItsLimbsOnTheHumanAndEveryRegionIsLargeEnough) {
  const Mesh m = usable_mesh("human_man.obj");
  const FeatureOptions o;
  const Features f = detect_features(m, o);
  ASSERT_GE(f.regions.size(), 5u);          // the base, hands, feet, head at least
  EXPECT_GT(f.regions[0].area_share, 0.8);  // the paper's Figure 5: the base covers about 80%
  double total = 0;
  for (std::size_t r = 0; r < f.regions.size(); ++r) {
    EXPECT_GE(f.regions[r].area_share, o.min_region_share) << "region " << r;
    if (r > 0) EXPECT_LE(f.regions[r].area_share, f.regions[r - 1].area_share);
    EXPECT_EQ(f.region[f.regions[r].centroid_vertex], static_cast<int>(r)) << "region " << r;
    total += f.regions[r].area_share;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  ASSERT_EQ(f.region.size(), m.V.rows());
  EXPECT_GE(f.region.minCoeff(), 0);
  EXPECT_LT(f.region.maxCoeff(), static_cast<int>(f.regions.size()));
  // The reduced graph stays connected: its kept edges join every region.
  std::vector<int> root(f.regions.size());
  for (std::size_t r = 0; r < root.size(); ++r) root[r] = static_cast<int>(r);
  const auto find = [&](int r) {
    while (root[static_cast<std::size_t>(r)] != r) r = root[static_cast<std::size_t>(r)];
    return r;
  };
  for (const RegionEdge& e : f.edges) {
    EXPECT_LT(e.a, e.b);
    EXPECT_GT(e.geodesic, 0.0);
    if (e.kept) root[static_cast<std::size_t>(find(e.a))] = find(e.b);
  }
  for (std::size_t r = 1; r < root.size(); ++r) EXPECT_EQ(find(static_cast<int>(r)), find(0));
  for (const FeaturePoint& p : f.points) {
    EXPECT_EQ(f.region[p.vertex], p.region);
    EXPECT_EQ(p.intensity, f.concavity.intensity[p.vertex]);
  }
}

TEST(FeatureRegions, AreTheSameForAMovedAndRescaledCopyAndForASecondRun) {
  const Mesh m = usable_mesh("armadillo.obj");
  Mesh moved = m;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(2, -1, 1).normalized()).toRotationMatrix();
  moved.V = ((m.V * R.transpose()) * 40.0).rowwise() + Eigen::RowVector3d(-3, 9, 0.5);
  const Features f = detect_features(m), again = detect_features(m), g = detect_features(moved);
  EXPECT_EQ(f.region, again.region);
  EXPECT_EQ(f.region, g.region);
  ASSERT_EQ(f.points.size(), g.points.size());
  for (std::size_t k = 0; k < f.points.size(); ++k)
    EXPECT_EQ(f.points[k].vertex, g.points[k].vertex);
}

TEST(FeaturePoints, TheDeepestPointOfADentIsAConcaveFeaturePoint) {
  const Mesh m = dented_cube(5);
  const Features f = detect_features(m);
  Eigen::Index deepest = 0;
  f.concavity.intensity.maxCoeff(&deepest);
  bool found = false;
  for (const FeaturePoint& p : f.points) found = found || (p.maximum && p.vertex == deepest);
  EXPECT_TRUE(found);
  // The dent is a concave region of its own.
  EXPECT_TRUE(f.regions[static_cast<std::size_t>(f.region[deepest])].concave);
}

TEST(FeatureOptionsCheck, RefusesEachOptionOutOfRange) {
  const Mesh m = icosphere(2);
  const auto refused = [&](auto edit) {
    FeatureOptions o;
    edit(o);
    return thrown_error([&] { detect_features(m, o); }).code() == ErrorCode::InvalidArgument;
  };
  EXPECT_TRUE(refused([](FeatureOptions& o) { o.concavity_threshold = 0; }));
  EXPECT_TRUE(refused([](FeatureOptions& o) { o.crease_angle_deg = 200; }));
  EXPECT_TRUE(refused([](FeatureOptions& o) { o.min_region_share = 1; }));
  EXPECT_TRUE(refused([](FeatureOptions& o) { o.reduce_length = -1; }));
  EXPECT_TRUE(refused([](FeatureOptions& o) { o.extremum_radius = 0; }));
  EXPECT_TRUE(refused([](FeatureOptions& o) { o.max_points_per_region = -1; }));
}
