// Tests of thermal_init (paper §3.1, after Brechbühler, Gerig and Kübler): unit vectors, poles at
// the diameter ends, harmonic latitude and longitude (with the 2π jump across the date line), no
// folds on convex meshes, determinism, progress; and, on the shared meshes, the folds it leaves
// (recorded, not asserted: the paper says the thermal map can fold on long-limbed shapes).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "helpers.h"
#include "sphere/diameter.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/sphere/sphere_init.h"

namespace spheremorph::test {
namespace {

constexpr double kPi = std::numbers::pi;

// Subtracts the mean vertex and divides by the largest norm (normalise.cpp is not ours to use).
Mesh centred(Mesh m) {
  const Eigen::RowVector3d mean = m.V.colwise().mean();
  m.V.rowwise() -= mean;
  m.V /= m.V.rowwise().norm().maxCoeff();
  return m;
}

Mesh load(const std::string& name) {
  return centred(prepare_usable_mesh(read_soup(shared_mesh(name))));
}

// The octahedron with each face cut into m^2 triangles, vertices projected to the unit sphere and
// then scaled by `axes` (an ellipsoid when they differ): a convex mesh, outward.
Mesh octasphere(int m, const Eigen::Vector3d& axes = Eigen::Vector3d::Ones()) {
  const Mesh octa = to_mesh(octahedron());
  Mesh out;
  std::map<std::array<long long, 3>, int> ids;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  auto vertex = [&](int f, int i, int j) {
    const Eigen::Vector3d p = (octa.V.row(octa.F(f, 0)) * (m - i - j) +
                               octa.V.row(octa.F(f, 1)) * i + octa.V.row(octa.F(f, 2)) * j) /
                              m;
    const std::array<long long, 3> key = {std::llround(p.x() * 1e9), std::llround(p.y() * 1e9),
                                          std::llround(p.z() * 1e9)};
    const auto [it, fresh] = ids.emplace(key, static_cast<int>(points.size()));
    if (fresh) points.push_back(p.normalized().cwiseProduct(axes));
    return it->second;
  };
  for (int f = 0; f < 8; ++f) {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; i + j < m; ++j) {
        faces.emplace_back(vertex(f, i, j), vertex(f, i + 1, j), vertex(f, i, j + 1));
        if (i + j + 2 <= m) {
          faces.emplace_back(vertex(f, i + 1, j), vertex(f, i + 1, j + 1), vertex(f, i, j + 1));
        }
      }
    }
  }
  out.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t v = 0; v < points.size(); ++v)
    out.V.row(static_cast<Eigen::Index>(v)) = points[v];
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) out.F.row(static_cast<Eigen::Index>(f)) = faces[f];
  return out;
}

Point3 point(const Eigen::MatrixX3d& S, int v) { return {S(v, 0), S(v, 1), S(v, 2)}; }

// Faces that are not positively oriented on the sphere (exact predicate): det <= 0.
int folded_faces(const Mesh& mesh, const Eigen::MatrixX3d& S) {
  int folded = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (orient_sphere(point(S, mesh.F(f, 0)), point(S, mesh.F(f, 1)), point(S, mesh.F(f, 2))) <=
        0) {
      ++folded;
    }
  }
  return folded;
}

std::vector<std::set<int>> neighbours(const Mesh& mesh) {
  std::vector<std::set<int>> nb(static_cast<std::size_t>(mesh.V.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      nb[static_cast<std::size_t>(mesh.F(f, k))].insert(mesh.F(f, (k + 1) % 3));
      nb[static_cast<std::size_t>(mesh.F(f, (k + 1) % 3))].insert(mesh.F(f, k));
    }
  }
  return nb;
}

// The properties every thermal map has: unit vectors, the poles at the ends of the diameter
// (north = the smaller id) at (0, 0, ±1), and a latitude θ = acos(z) that is harmonic (each
// non-pole vertex at the mean of its neighbours) and hence has no local extremum but the poles.
void check_map(const Mesh& mesh, const InitResult& r, const std::string& what) {
  ASSERT_EQ(r.S.rows(), mesh.V.rows()) << what;
  for (Eigen::Index v = 0; v < r.S.rows(); ++v) {
    ASSERT_LE(std::abs(r.S.row(v).norm() - 1), 1e-12) << what << " vertex " << v;
  }
  const detail::Diameter d = detail::mesh_diameter(mesh.V);
  const int north = d.pair[0], south = d.pair[1];
  EXPECT_EQ(r.S.row(north), Eigen::RowVector3d(0, 0, 1)) << what;
  EXPECT_EQ(r.S.row(south), Eigen::RowVector3d(0, 0, -1)) << what;
  EXPECT_NE(r.detail.find("north pole " + std::to_string(north) + ", south pole " +
                          std::to_string(south)),
            std::string::npos)
      << r.detail;
  EXPECT_NE(r.detail.find("date line of "), std::string::npos) << r.detail;

  const auto nb = neighbours(mesh);
  int not_harmonic = 0, extrema = 0;
  for (int v = 0; v < mesh.V.rows(); ++v) {
    if (v == north || v == south) continue;
    const double theta = std::acos(std::clamp(r.S(v, 2), -1.0, 1.0));
    double mean = 0;
    bool higher = false, lower = false;
    for (int w : nb[static_cast<std::size_t>(v)]) {
      mean += std::acos(std::clamp(r.S(w, 2), -1.0, 1.0));
      higher = higher || r.S(w, 2) < r.S(v, 2);
      lower = lower || r.S(w, 2) > r.S(v, 2);
    }
    mean /= static_cast<double>(nb[static_cast<std::size_t>(v)].size());
    not_harmonic += !(std::abs(theta - mean) <= 1e-9);
    extrema += !(higher && lower);
    EXPECT_GT(theta, 0) << what << " vertex " << v;
    EXPECT_LT(theta, kPi) << what << " vertex " << v;
  }
  EXPECT_EQ(not_harmonic, 0) << what;
  EXPECT_EQ(extrema, 0) << what;
}

// φ wrapped to (-π, π].
double wrap(double a) { return std::remainder(a, 2 * kPi); }

TEST(ThermalInit, ConvexMeshesHaveNoFolds) {
  for (int m : {1, 2, 5, 12}) {
    const Mesh mesh = octasphere(m);
    const InitResult r = thermal_init(mesh);
    const std::string what = "octasphere " + std::to_string(m);
    check_map(mesh, r, what);
    EXPECT_EQ(folded_faces(mesh, r.S), 0) << what;
  }
  // Stretched convex meshes: ellipsoids.
  for (const Eigen::Vector3d axes : {Eigen::Vector3d(2, 1, 1), Eigen::Vector3d(1, 0.6, 0.3)}) {
    const Mesh mesh = octasphere(10, axes);
    const InitResult r = thermal_init(mesh);
    check_map(mesh, r, "ellipsoid");
    EXPECT_EQ(folded_faces(mesh, r.S), 0) << axes.transpose();
  }
}

TEST(ThermalInit, OctahedronMapsToItself) {
  const Mesh mesh = to_mesh(octahedron());
  const InitResult r = thermal_init(mesh);
  check_map(mesh, r, "octahedron");
  EXPECT_EQ(folded_faces(mesh, r.S), 0);
  // The four equator vertices at quarter turns.
  for (int v = 0; v < 6; ++v) {
    const double z = r.S(v, 2);
    if (std::abs(z) < 0.5) {
      EXPECT_NEAR(z, 0, 1e-15);
      const double phi = std::atan2(r.S(v, 1), r.S(v, 0));
      EXPECT_NEAR(std::remainder(phi, kPi / 2), 0, 1e-12) << v;
    }
  }
}

// The longitude is harmonic with the 2π jump: at every non-pole vertex the wrapped differences to
// its non-pole neighbours sum to 0, and φ turns once, counter-clockwise, around each pole.
TEST(ThermalInit, LongitudeJumpsAcrossTheDateLine) {
  const Mesh mesh = octasphere(9);
  const InitResult r = thermal_init(mesh);
  const detail::Diameter d = detail::mesh_diameter(mesh.V);
  const auto nb = neighbours(mesh);
  auto phi = [&](int v) { return std::atan2(r.S(v, 1), r.S(v, 0)); };
  for (int v = 0; v < mesh.V.rows(); ++v) {
    if (v == d.pair[0] || v == d.pair[1]) continue;
    double sum = 0;
    for (int w : nb[static_cast<std::size_t>(v)]) {
      if (w != d.pair[0] && w != d.pair[1]) sum += wrap(phi(w) - phi(v));
    }
    EXPECT_NEAR(sum, 0, 1e-9) << "vertex " << v;
  }
  // Around each pole, following its faces counter-clockwise seen from outside.
  for (int pole : {d.pair[0], d.pair[1]}) {
    std::map<int, int> next;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        if (mesh.F(f, k) == pole) next[mesh.F(f, (k + 1) % 3)] = mesh.F(f, (k + 2) % 3);
      }
    }
    double turn = 0;
    const int start = next.begin()->first;
    int v = start;
    do {
      turn += wrap(phi(next[v]) - phi(v));
      v = next[v];
    } while (v != start);
    // Counter-clockwise seen from outside is +φ at the north pole (seen from +z) and -φ at the
    // south pole (seen from -z).
    EXPECT_NEAR(turn, pole == d.pair[0] ? 2 * kPi : -2 * kPi, 1e-9) << "pole " << pole;
  }
}

TEST(ThermalInit, NeighbouringPolesStillGiveAMap) {
  // In a tetrahedron every pair is an edge: the date line must go through a third vertex. The two
  // faces holding both poles are degenerate on the sphere (the poles are antipodal).
  const Mesh mesh = tetrahedron_mesh();
  const InitResult r = thermal_init(mesh);
  for (int v = 0; v < 4; ++v) EXPECT_LE(std::abs(r.S.row(v).norm() - 1), 1e-12);
  EXPECT_NE(r.detail.find("date line of 2 edges"), std::string::npos) << r.detail;
}

TEST(ThermalInit, DeterministicAndReportsProgress) {
  const Mesh mesh = load("bunny_small.obj");
  std::vector<double> fractions;
  ThermalInitOptions options;
  options.progress = [&](const std::string& stage, double f, const std::string& note) {
    EXPECT_EQ(stage, "init");
    fractions.push_back(f);
    EXPECT_FALSE(note.empty());
  };
  const InitResult a = thermal_init(mesh, options);
  const InitResult b = thermal_init(mesh);
  ASSERT_EQ(a.S.rows(), b.S.rows());
  EXPECT_EQ(std::memcmp(a.S.data(), b.S.data(), sizeof(double) * a.S.size()), 0);
  EXPECT_EQ(a.detail, b.detail);
  ASSERT_GE(fractions.size(), 3u);
  EXPECT_EQ(fractions.front(), 0);
  EXPECT_EQ(fractions.back(), 1);
  for (std::size_t k = 1; k < fractions.size(); ++k) EXPECT_GE(fractions[k], fractions[k - 1]);
}

TEST(ThermalInit, RejectsMalformedInput) {
  Mesh mesh = to_mesh(octahedron());
  mesh.F(3, 1) = 17;
  try {
    thermal_init(mesh);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
  }
}

// Every usable shared mesh: the map's invariant properties are asserted; the folded faces and the
// time are recorded (test XML properties and the log) for the report, not asserted.
TEST(ThermalInit, SharedMeshes) {
  const char* names[] = {"fish.obj",      "spot_small.obj", "bunny_small.obj", "goathead.obj",
                         "spot.obj",      "spot_quads.obj", "wingnut.obj",     "bunny.obj",
                         "penguin.obj",   "max_planck.obj", "human_man.obj",   "human_woman.obj",
                         "cat.obj",       "hand.obj",       "plane.obj",       "fandisk.obj",
                         "armadillo.obj", "horse.ply"};
  for (const char* name : names) {
    const Mesh mesh = load(name);
    const auto start = std::chrono::steady_clock::now();
    const InitResult r = thermal_init(mesh);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    check_map(mesh, r, name);
    const int folded = folded_faces(mesh, r.S);
    // Faces positive but thinner than floating point resolves (crowding on long limbs).
    int thin = 0;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      const Eigen::Vector3d a = r.S.row(mesh.F(f, 0)), b = r.S.row(mesh.F(f, 1)),
                            c = r.S.row(mesh.F(f, 2));
      thin += std::abs(a.dot(b.cross(c))) < 1e-12;
    }
    std::printf("[ thermal ] %-16s %6d V %6d F: %5d folded, %5d thinner than 1e-12, %.3f s; %s\n",
                name, static_cast<int>(mesh.V.rows()), static_cast<int>(mesh.F.rows()), folded,
                thin, seconds, r.detail.c_str());
    const std::string key = std::string(name).substr(0, std::string(name).find('.'));
    RecordProperty(key + "_folded", folded);
    RecordProperty(key + "_thin", thin);
    RecordProperty(key + "_ms", static_cast<int>(seconds * 1000));
  }
}

}  // namespace
}  // namespace spheremorph::test
