// Shared test helpers: tiny generated meshes, paths to ../shared and the corpus, temp files.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "spheremorph/errors.h"
#include "spheremorph/io.h"
#include "spheremorph/mesh.h"
#include "spheremorph/repair.h"
#include "spheremorph/soup.h"
#include "spheremorph/subdivide.h"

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

inline Mesh tetrahedron_mesh() { return to_mesh(tetrahedron()); }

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
