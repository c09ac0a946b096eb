// Normalisation frame: invariance under translation and scale, the round trip, the unit ball,
// area weighting (a cube tessellated unevenly), extreme scales, thread independence and errors.
#include "spheremorph/sphere/normalise.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"

namespace spheremorph {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // 2^-52

Mesh bunny() { return prepare_usable_mesh(read_soup(test::shared_mesh("bunny_small.obj"))); }

double max_abs_diff(const Eigen::MatrixX3d& A, const Eigen::MatrixX3d& B) {
  return (A - B).cwiseAbs().maxCoeff();
}

/// The cube [0,1]^3, closed, with the top face (z = 1) cut into an n x n grid of squares and
/// every other face a fan of few large triangles, so that most vertices lie on the top.
Mesh uneven_cube(int n) {
  std::vector<Eigen::RowVector3d> P;
  std::vector<Eigen::RowVector3i> T;
  // Top grid: vertex (i, j) at (i/n, j/n, 1).
  auto top = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) P.emplace_back(double(i) / n, double(j) / n, 1.0);
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      T.emplace_back(top(i, j), top(i + 1, j), top(i + 1, j + 1));
      T.emplace_back(top(i, j), top(i + 1, j + 1), top(i, j + 1));
    }
  }
  // Bottom corners.
  const int b0 = static_cast<int>(P.size());
  P.emplace_back(0, 0, 0);
  P.emplace_back(1, 0, 0);
  P.emplace_back(1, 1, 0);
  P.emplace_back(0, 1, 0);
  T.emplace_back(b0, b0 + 2, b0 + 1);
  T.emplace_back(b0, b0 + 3, b0 + 2);
  // Each side: its top edge is a run of n + 1 grid vertices from corner `from` to corner `to`
  // (counter-clockwise seen from above), its bottom edge two corners; a fan from the bottom
  // corner under `from` over the top run, and one triangle to the other bottom corner.
  struct Side {
    int bottom_from, bottom_to;
    int i0, j0, di, dj;
  };
  const Side sides[4] = {{b0 + 0, b0 + 1, 0, 0, 1, 0},
                         {b0 + 1, b0 + 2, n, 0, 0, 1},
                         {b0 + 2, b0 + 3, n, n, -1, 0},
                         {b0 + 3, b0 + 0, 0, n, 0, -1}};
  for (const Side& s : sides) {
    for (int k = 0; k < n; ++k) {
      const int t0 = top(s.i0 + k * s.di, s.j0 + k * s.dj);
      const int t1 = top(s.i0 + (k + 1) * s.di, s.j0 + (k + 1) * s.dj);
      T.emplace_back(s.bottom_from, t1, t0);
    }
    T.emplace_back(s.bottom_from, s.bottom_to, top(s.i0 + n * s.di, s.j0 + n * s.dj));
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(P.size()), 3);
  m.F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (std::size_t i = 0; i < P.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = P[i];
  for (std::size_t i = 0; i < T.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = T[i];
  return m;
}

double surface_area(const Mesh& m) {
  double a = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
    a += (p1 - p0).cross(p2 - p0).norm() / 2;
  }
  return a;
}

TEST(Normalise, CentredMeshIsInvariantUnderTranslationAndScale) {
  const Mesh m = bunny();
  Mesh moved = m;
  const Eigen::RowVector3d shift(12.5, -40.0, 7.25);
  const double factor = 3.7;
  moved.V = (m.V * factor).rowwise() + shift;

  Frame f0, f1;
  const Mesh c0 = centred_mesh(m, &f0), c1 = centred_mesh(moved, &f1);
  EXPECT_EQ(c0.F, m.F);
  // Centred coordinates are of size <= 1, so absolute = relative here.
  EXPECT_LE(max_abs_diff(c0.V, c1.V), 1e-12);
  EXPECT_NEAR(f1.scale / (f0.scale * factor), 1.0, 1e-12);
  EXPECT_LE((f1.centre - (f0.centre * factor + shift)).norm(), 1e-12 * f1.scale);
}

TEST(Normalise, RoundTripIsWithinRoundingOfTheBoundingBoxDiagonal) {
  const Mesh m = bunny();
  const Frame f = normalisation_frame(m);
  const double diagonal = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  const Eigen::MatrixX3d back = from_frame(f, to_frame(f, m.V));
  EXPECT_LE(max_abs_diff(back, m.V), 1e-15 * diagonal);
}

TEST(Normalise, FarthestVertexIsOnTheUnitSphere) {
  for (const Mesh& m : {bunny(), uneven_cube(7), test::tetrahedron_mesh()}) {
    const Mesh c = centred_mesh(m);
    const double max_norm = c.V.rowwise().norm().maxCoeff();
    EXPECT_NEAR(max_norm, 1.0, 4 * kEps);
  }
}

TEST(Normalise, CentreIsTheAreaWeightedCentroidNotTheVertexMean) {
  const Mesh m = uneven_cube(30);
  // The test means something only if vertex averaging would be far off: most vertices are on top.
  ASSERT_GT(m.V.col(2).mean(), 0.9);
  ASSERT_NEAR(surface_area(m), 6.0, 1e-12);
  const Frame f = normalisation_frame(m);
  EXPECT_LE((f.centre - Eigen::RowVector3d(0.5, 0.5, 0.5)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(f.scale, std::sqrt(3.0) / 2, 4 * kEps);
}

TEST(Normalise, TinyAndHugeMeshesKeepTheirRelativeAccuracy) {
  // Without rescaling, the cross products of a 1e-200 cube underflow to 0 (a false ZERO_AREA),
  // and those of a 1e200 cube overflow.
  const Mesh unit = uneven_cube(5);
  for (double size : {1e-200, 1e200}) {
    Mesh m = unit;
    m.V *= size;
    const Frame f = normalisation_frame(m);
    EXPECT_LE((f.centre / size - Eigen::RowVector3d(0.5, 0.5, 0.5)).cwiseAbs().maxCoeff(), 1e-14)
        << size;
    EXPECT_NEAR(f.scale / size, std::sqrt(3.0) / 2, 1e-14) << size;
  }
}

TEST(Normalise, FrameDoesNotDependOnTheThreadCount) {
  const Mesh m = uneven_cube(120);  // ~29000 faces: several blocks
  ASSERT_GT(m.F.rows(), 3 * 8192);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Frame one = normalisation_frame(m);
  omp_set_num_threads(2);
  const Frame two = normalisation_frame(m);
  omp_set_num_threads(saved);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(one.centre(k), two.centre(k));
  EXPECT_EQ(one.scale, two.scale);
}

ErrorCode code_of(const Mesh& m, std::string* message = nullptr) {
  try {
    normalisation_frame(m);
  } catch (const Error& e) {
    if (message) *message = e.message();
    return e.code();
  }
  ADD_FAILURE() << "no error";
  return ErrorCode::Internal;
}

TEST(Normalise, EmptyMeshIsAnInvalidArgument) {
  EXPECT_EQ(code_of(Mesh{}), ErrorCode::InvalidArgument);
  Mesh no_faces = test::tetrahedron_mesh();
  no_faces.F.resize(0, 3);
  EXPECT_EQ(code_of(no_faces), ErrorCode::InvalidArgument);
}

TEST(Normalise, NonFiniteCoordinateNamesTheFirstVertex) {
  Mesh m = uneven_cube(3);
  m.V(9, 1) = std::numeric_limits<double>::infinity();
  m.V(4, 2) = std::nan("");
  std::string message;
  EXPECT_EQ(code_of(m, &message), ErrorCode::InvalidArgument);
  EXPECT_NE(message.find("vertex 4 "), std::string::npos) << message;
  EXPECT_NE(message.find("2 vertices in all"), std::string::npos) << message;
  EXPECT_THROW(centred_mesh(m), Error);
}

TEST(Normalise, ZeroTotalAreaIsZeroArea) {
  Mesh m = test::tetrahedron_mesh();
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) m.V.row(v) = Eigen::RowVector3d(v, 2.0 * v, -v);
  std::string message;
  EXPECT_EQ(code_of(m, &message), ErrorCode::ZeroArea);
  EXPECT_NE(message.find("4 faces"), std::string::npos) << message;
}

}  // namespace
}  // namespace spheremorph
