// Shared test helpers: tiny generated meshes, paths to ../shared and the corpus, temp files.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/core/soup.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/io/io.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/sphere/normalise.h"

namespace spheremorph::test {

inline std::string shared_dir() { return SPHEREMORPH_SHARED_DIR; }
inline std::string shared_mesh(const std::string& name) { return shared_dir() + "/meshes/" + name; }
inline std::string corpus(const std::string& rel) {
  return std::string(SPHEREMORPH_CORPUS_DIR) + "/" + rel;
}
inline std::string cli_path() { return SPHEREMORPH_CLI; }

/// A fresh empty folder under the system temp dir, removed when the test binary exits.
inline std::filesystem::path temp_dir() {
  struct Folder {
    std::filesystem::path path;
    Folder() {
      path = std::filesystem::temp_directory_path() /
             ("spheremorph-test-" + std::to_string(::getpid()));
      std::filesystem::remove_all(path);
      std::filesystem::create_directories(path);
    }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder folder;
  return folder.path;
}

/// Writes bytes to a file in temp_dir() and returns its path.
inline std::string write_temp(const std::string& name, const std::string& bytes) {
  const auto path = temp_dir() / name;
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

inline PolygonSoup soup_of(const std::vector<std::array<double, 3>>& P,
                           const std::vector<std::vector<std::int32_t>>& faces) {
  PolygonSoup s;
  s.positions = P;
  for (const auto& f : faces) s.add_face(f.data(), static_cast<std::int64_t>(f.size()));
  return s;
}

/// Regular tetrahedron, outward (counter-clockwise seen from outside).
inline PolygonSoup tetrahedron() {
  return soup_of({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}},
                 {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
}

/// Unit cube [0,1]^3 as 6 outward quads.
inline PolygonSoup cube_quads() {
  return soup_of(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
}

/// Octahedron, outward.
inline PolygonSoup octahedron() {
  return soup_of(
      {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
      {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
}

/// The corners of face f of a soup.
inline std::vector<std::int32_t> face(const PolygonSoup& s, std::int64_t f) {
  return std::vector<std::int32_t>(s.face_begin(f), s.face_begin(f) + s.face_size(f));
}

/// Six times the signed volume of a triangle soup, about the origin.
inline double six_volume(const PolygonSoup& s) {
  double v = 0;
  for (std::int64_t f = 0; f < s.face_count(); ++f) {
    const auto& a = s.positions[s.face_begin(f)[0]];
    const auto& b = s.positions[s.face_begin(f)[1]];
    const auto& c = s.positions[s.face_begin(f)[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v;
}

/// The Error that parsing `bytes` as `format` (named `name`) throws; a test failure when none is.
inline Error parse_error(const std::string& bytes, Format format, const std::string& name,
                         const ReadOptions& options = {}) {
  try {
    parse_soup(bytes, format, name, options);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << bytes.substr(0, 200);
  return Error(ErrorCode::Internal, "no error");
}

/// Parses a text file expecting an Error with `code` at `line`, whose message names the file;
/// returns the message (without location).
inline std::string expect_parse_error(const std::string& text, Format format,
                                      const std::string& name, ErrorCode code, std::int64_t line,
                                      const ReadOptions& options = {}) {
  const Error e = parse_error(text, format, name, options);
  EXPECT_EQ(error_code_name(e.code()), std::string(error_code_name(code))) << e.what();
  EXPECT_EQ(e.where().line, line) << e.what();
  EXPECT_EQ(e.where().file, name);
  EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  return e.message();
}

/// The Error that f throws; a test failure (and an Internal error) when it throws none.
inline Error thrown_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error thrown";
  return Error(ErrorCode::Internal, "no error thrown");
}

inline Mesh tetrahedron_mesh() { return to_mesh(tetrahedron()); }

/// The exit code and stdout of one run of the tool.
struct CliRun {
  int code = -1;
  std::string out;
};

/// Runs a shell command line and captures its standard output and exit code.
inline CliRun run_shell(const std::string& cmd) {
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

/// `morph` flags for the quickest pipeline (the paper objective's maps, no feature stage), for the
/// tests of the command's outputs, messages and limits: the default pipeline has tests of its
/// own, and under the sanitizers it takes ten times as long.
inline constexpr const char* kQuickMorph = " --features off --objective paper";

/// Runs the tool with arguments (already shell-quoted where needed); stderr is dropped unless
/// merged into the captured output.
inline CliRun run_cli(const std::string& args, bool merge_stderr = false) {
  return run_shell("timeout 300 " + cli_path() + " " + args +
                   (merge_stderr ? " 2>&1" : " 2>/dev/null"));
}

/// A path quoted for the shell.
inline std::string q(const std::string& s) { return "'" + s + "'"; }

/// A usable mesh of ../shared/meshes, read and given the lossless fixes (horse.ply is flipped).
inline Mesh usable_mesh(const std::string& name) {
  return prepare_usable_mesh(read_soup(shared_mesh(name)));
}

/// Every usable genus-0 mesh of ../shared/meshes (README table), smallest first.
inline std::vector<std::string> usable_mesh_names() {
  return {"spot_small.obj", "fish.obj",      "bunny_small.obj", "goathead.obj", "spot.obj",
          "spot_quads.obj", "wingnut.obj",   "bunny.obj",       "penguin.obj",  "max_planck.obj",
          "fandisk.obj",    "human_man.obj", "human_woman.obj", "cat.obj",      "hand.obj",
          "plane.obj",      "armadillo.obj", "horse.ply"};
}

/// A deterministic value in [-1, 1] per index (splitmix64).
inline double noise(std::uint64_t i) {
  std::uint64_t z = i + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / static_cast<double>(1ULL << 52) - 1.0;
}

/// The surface area of a triangle mesh.
inline double surface_area(const Mesh& m) {
  double s = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    s += 0.5 * (m.V.row(m.F(f, 1)) - m.V.row(m.F(f, 0)))
                   .cross(m.V.row(m.F(f, 2)) - m.V.row(m.F(f, 0)))
                   .norm();
  }
  return s;
}

/// An icosahedron subdivided `levels` times (each face into four), on the unit sphere, outward.
inline Mesh icosphere(int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::RowVector3d> P = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                       {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                       {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : P) p.normalize();
  std::vector<std::array<int, 3>> T = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      P.push_back((P[a] + P[b]).normalized());
      return mid[key] = static_cast<int>(P.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& [a, b, c] : T) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    T = std::move(next);
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(P.size()), 3);
  for (std::size_t i = 0; i < P.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = P[i];
  m.F.resize(static_cast<Eigen::Index>(T.size()), 3);
  for (std::size_t i = 0; i < T.size(); ++i)
    m.F.row(static_cast<Eigen::Index>(i)) << T[i][0], T[i][1], T[i][2];
  return m;
}

/// The unit icosphere bent into an arc: first stretched to an ellipsoid of half-axes
/// (length, width, width), then its long axis wrapped around a circle of radius `radius` in the
/// xz plane (orientation-preserving while radius > width).
inline Mesh bent_ellipsoid(int levels, double length, double width, double radius) {
  Mesh m = icosphere(levels);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double X = length * m.V(v, 0), Y = width * m.V(v, 1), Z = width * m.V(v, 2);
    const double t = X / radius;
    m.V.row(v) << (radius - Z) * std::sin(t), Y, radius - (radius - Z) * std::cos(t);
  }
  return centred_mesh(m);
}

/// A star-shaped closed mesh around the origin: an octahedron subdivided `levels` times, each
/// vertex pushed to radius 1 + amplitude * (a deterministic pseudo-random number in [-1, 1]).
inline Mesh star_sphere(int levels, double amplitude) {
  Mesh m = subdivide_midpoint(to_mesh(octahedron()), levels);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double r = static_cast<double>(state >> 11) / static_cast<double>(1ull << 53);
    m.V.row(v) = m.V.row(v).normalized() * (1 + amplitude * (2 * r - 1));
  }
  return m;
}

}  // namespace spheremorph::test
