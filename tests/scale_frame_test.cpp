// Coordinate scale (issue 14, robustness.md G2): geometry is computed in a power-of-two frame
// (core/scale_frame.h), so that a mesh of size 1e-300 or 1e300 is checked, mapped and has its
// features found as one of size 1; what a float32 output cannot hold is refused before any work
// (OUT_OF_RANGE), and `convert --scale` brings a mesh into range.
#include "spheremorph/core/scale_frame.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "../app/exit_codes.h"
#include "helpers.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/float32_range.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/morph_export.h"
#include "spheremorph/prepare/repair.h"
#include "spheremorph/prepare/validate.h"

namespace fs = std::filesystem;
using namespace spheremorph;
using namespace spheremorph::test;
using json = nlohmann::json;

namespace {

/// spot_small's soup with every coordinate multiplied by `s`.
PolygonSoup scaled_soup(double s) {
  PolygonSoup soup = read_soup(shared_mesh("spot_small.obj"));
  for (auto& p : soup.positions) {
    for (double& x : p) x *= s;
  }
  return soup;
}

/// An OBJ of a shared mesh with every coordinate times `s`, in a folder of its own.
std::string scaled_obj(const std::string& mesh, double s, const std::string& name) {
  Mesh m = usable_mesh(mesh);
  m.V *= s;
  const fs::path dir = temp_dir() / "scaled";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  write_mesh(path, m, Format::Obj);
  return path;
}

Mesh mesh_of(const std::string& path) { return prepare_usable_mesh(read_soup(path)); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = temp_dir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Outcome {
  int code = -1;
  std::string err;
};

Outcome run(const std::string& args) {
  const std::string err_file = (temp_dir() / "scale_stderr.txt").string();
  const CliRun r = run_shell("timeout 300 " + cli_path() + " " + args + " 2>" + q(err_file));
  std::ifstream in(err_file);
  return Outcome{r.code, std::string(std::istreambuf_iterator<char>(in), {})};
}

}  // namespace

TEST(ScaleFrame, IsTheIdentityForOrdinarySizesAndAPowerOfTwoElsewhere) {
  for (double h : {1.0, 0x1p-20, 0x1p20, 0.37, 1e5, 0.0, -1.0, HUGE_VAL, std::nan("")}) {
    EXPECT_TRUE(scale_frame_for(h).identity()) << h;
  }
  EXPECT_EQ(scale_frame_for(0x1p21).exponent, 21);
  EXPECT_EQ(scale_frame_for(0x1.8p-21).exponent, -21);
  EXPECT_EQ(scale_frame_for(1e300).exponent, std::ilogb(1e300));
  EXPECT_EQ(scale_frame_for(DBL_MAX).exponent, 1023);
  EXPECT_EQ(scale_frame_for(4.9e-324).exponent, -1074);  // the smallest subnormal
  // The larger one of two, so that a blend of the two stays finite.
  EXPECT_EQ(common_frame({-300}, {0}).exponent, 0);
  EXPECT_EQ(common_frame({-300}, {-200}).exponent, -200);
  EXPECT_EQ(common_frame({120}, {3}).exponent, 120);
}

TEST(ScaleFrame, BringsTheHalfExtentIntoOneToTwoAndBackToTheSameBits) {
  for (int k : {-1000, -500, -60, 60, 500, 960}) {
    Mesh m = usable_mesh("spot_small.obj");
    m.V = m.V.unaryExpr([k](double x) { return std::ldexp(x, k); });
    const ScaleFrame f = scale_frame_of(m.V);
    ASSERT_FALSE(f.identity()) << k;
    Mesh framed = scaled_into(m, f);
    const double half =
        ((framed.V.colwise().maxCoeff() - framed.V.colwise().minCoeff()) / 2).maxCoeff();
    EXPECT_GE(half, 1.0) << k;
    EXPECT_LT(half, 2.0) << k;
    scale_back(framed.V, f);
    EXPECT_TRUE(framed.V == m.V) << "scaling by 2^" << -f.exponent << " and back is exact, k " << k;
  }
}

TEST(ScaleFrame, ValidationGivesTheSameVerdictAtEveryScale) {
  const ValidationReport at_one = validate(scaled_soup(1));
  ASSERT_TRUE(at_one.usable());
  for (double s : {1e-300, 1e-200, 1e-100, 1e-50, 1e40, 1e80, 1e160, 1e300, 0x1p-1000, 0x1p1000}) {
    const ValidationReport r = validate(scaled_soup(s));
    EXPECT_TRUE(r.usable()) << s << ": " << (r.problems.empty() ? "" : r.problems[0].message);
    EXPECT_EQ(r.orientation, Orientation::Outward) << s;
    EXPECT_EQ(r.genus, at_one.genus) << s;
  }
  // The figures are in the input's units: exactly representable ones agree with those at size 1
  // to rounding (the frame differs from the identity by a power of two).
  for (int k : {-300, -150, 150, 300}) {  // volumes 2^(3k) stay normal
    const ValidationReport r = validate(scaled_soup(std::ldexp(1.0, k)));
    EXPECT_NEAR(std::ldexp(r.surface_area, -2 * k) / at_one.surface_area, 1.0, 1e-12) << k;
    EXPECT_NEAR(std::ldexp(r.signed_volume, -3 * k) / at_one.signed_volume, 1.0, 1e-12) << k;
    EXPECT_GT(r.signed_volume, 0) << k;
  }
}

TEST(ScaleFrame, LargeOffsetsGiveTheSameVerdict) {
  // robustness.md G2, offsets (UTM-like coordinates): the mesh of size 1 moved far away on every
  // axis, where a double's ulp is up to 1.2e-7 of its size (at 1e9).
  const ValidationReport at_one = validate(scaled_soup(1));
  ASSERT_TRUE(at_one.usable());
  for (double offset : {5e5, 4e6, 1e9}) {
    PolygonSoup s = scaled_soup(1);
    for (auto& p : s.positions) {
      for (double& x : p) x += offset;
    }
    const ValidationReport r = validate(s);
    EXPECT_TRUE(r.usable()) << offset << ": " << (r.problems.empty() ? "" : r.problems[0].message);
    EXPECT_EQ(r.orientation, Orientation::Outward) << offset;
    EXPECT_EQ(r.genus, at_one.genus) << offset;
  }
}

TEST(ScaleFrame, AllVerticesAtOnePointAreRefused) {
  // robustness.md G2, a zero bounding box: a tetrahedron's faces on four copies of one point.
  // As read every face has exactly zero area; the exact weld makes them one vertex, the faces
  // then repeat it and are dropped, and nothing is left.
  const PolygonSoup s =
      parse_soup("v 1 1 1\nv 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n",
                 Format::Obj, "point.obj");
  const PrepareResult p = prepare(s);
  EXPECT_FALSE(p.usable());
  EXPECT_FALSE(p.input_usable());
  ASSERT_FALSE(p.before.problems.empty());
  EXPECT_EQ(p.before.problems[0].code, ErrorCode::ZeroArea) << p.before.problems[0].message;
  EXPECT_EQ(p.before.zero_area_faces.count, 4);
  ASSERT_FALSE(p.after.problems.empty());
  const Diagnostic& d = p.after.problems[0];
  EXPECT_EQ(d.code, ErrorCode::TooFew) << d.message;
  EXPECT_NE(d.message.find("0 referenced vertices and 0 faces"), std::string::npos) << d.message;
}

TEST(ScaleFrame, RepairsBuildTheSameMeshAtEveryScale) {
  // bunny_holes needs --fill-holes, whose triangulation compares areas and squared lengths; the
  // epsilon weld's distance is in the input's units.
  const PolygonSoup holes = read_soup(shared_mesh("bunny_holes.obj"));
  RepairOptions o;
  o.fill_holes = true;
  o.weld_epsilon = 1e-9;
  const PrepareResult at_one = prepare(holes, o);
  ASSERT_TRUE(at_one.usable());
  for (int k : {-900, -300, 300, 900}) {
    PolygonSoup s = holes;
    for (auto& p : s.positions) {
      for (double& x : p) x = std::ldexp(x, k);
    }
    RepairOptions scaled = o;
    scaled.weld_epsilon = std::ldexp(o.weld_epsilon, k);
    const PrepareResult r = prepare(s, scaled);
    EXPECT_TRUE(r.usable()) << k << ": "
                            << (r.after.problems.empty() ? "" : r.after.problems[0].message);
    EXPECT_EQ(r.soup.face_count(), at_one.soup.face_count()) << k;
    ASSERT_EQ(r.soup.vertex_count(), at_one.soup.vertex_count()) << k;
    // The positions are the input's, to the bit (scaled into the frame and back exactly).
    bool same = true;
    for (std::size_t v = 0; v < r.soup.positions.size(); ++v) {
      for (int c = 0; c < 3; ++c) {
        same = same && r.soup.positions[v][c] == std::ldexp(at_one.soup.positions[v][c], k);
      }
    }
    EXPECT_TRUE(same) << k;
  }
}

TEST(ScaleFrame, Float32RangeIsCheckedWithTheVertexOrTheSize) {
  Mesh m = usable_mesh("spot_small.obj");
  EXPECT_NO_THROW(check_float32_range(m.V, "spot"));
  EXPECT_NO_THROW(check_float32_range(m.V * 1e36, "spot"));
  EXPECT_NO_THROW(check_float32_range(m.V * 1e-29, "spot"));
  EXPECT_NO_THROW(check_float32_range(m.V * 1e38, "spot"));  // within float32, at 1.3e38
  EXPECT_THROW(check_float32_range(m.V * 1e38, "spot", kFloat32WhatToDo, kFloat32MorphLargest),
               Error);  // a morph's inputs keep 16 times headroom
  const Error big = thrown_error([&] { check_float32_range(m.V * 1e39, "spot for out.glb"); });
  EXPECT_EQ(big.code(), ErrorCode::OutOfRange);
  EXPECT_NE(std::string(big.what()).find("spot for out.glb: vertex "), std::string::npos)
      << big.what();
  const Error small = thrown_error([&] { check_float32_range(m.V * 1e-32, "spot"); });
  EXPECT_EQ(small.code(), ErrorCode::OutOfRange);
  EXPECT_NE(std::string(small.what()).find("across"), std::string::npos) << small.what();
  // The writers of float32 formats check it; those of doubles do not need to.
  m.V *= 1e40;
  for (Format f : {Format::Stl, Format::Glb}) {
    EXPECT_EQ(thrown_error([&] { encode_mesh(m, f); }).code(), ErrorCode::OutOfRange);
  }
  for (Format f : {Format::Obj, Format::Ply, Format::Off}) EXPECT_NO_THROW(encode_mesh(m, f));
}

TEST(CliScale, CheckMapAndFeaturesWorkAtAnyScale) {
  const fs::path d = fresh_dir("any_scale");
  const Outcome f1 = run("features " + q(scaled_obj("spot_small.obj", 1, "spot_1.obj")) + " -o " +
                         q((d / "f1.ply").string()) + " --json " + q((d / "f1.json").string()));
  ASSERT_EQ(f1.code, 0) << f1.err;
  const json j1 = json::parse(std::ifstream(d / "f1.json"));
  for (double s : {1e-300, 1e-100, 1e160, 1e300}) {
    const std::string in = scaled_obj("spot_small.obj", s, "spot.obj");
    EXPECT_EQ(run("check " + q(in)).code, 0) << s;
    EXPECT_EQ(run("map " + q(in) + " -o " + q((d / "s.obj").string())).code, 0) << s;
    const Outcome f = run("features " + q(in) + " -o " + q((d / "f.ply").string()) + " --json " +
                          q((d / "f.json").string()));
    ASSERT_EQ(f.code, 0) << s << ": " << f.err;
    const json j = json::parse(std::ifstream(d / "f.json"));
    EXPECT_NE(j["scale_exponent"].get<int>(), 0) << s;
    EXPECT_EQ(j["regions"].size(), j1["regions"].size()) << s;
    EXPECT_EQ(j["points"].size(), j1["points"].size()) << s;
  }
}

TEST(CliScale, MorphRunsInTheFrameAndWritesTheInputsUnits) {
  const fs::path d = fresh_dir("morph_scale");
  for (double s : {1e-28, 1e30}) {
    const std::string a = scaled_obj("spot_small.obj", s, "a.obj");
    const std::string b = scaled_obj("bunny_small.obj", s, "b.obj");
    const fs::path glb = d / "m.glb";
    // The default pipeline at the small scale; at the large one the quickest (the same frame).
    const Outcome r = run("morph " + q(a) + " " + q(b) + " -o " + q(glb.string()) + " --report " +
                          q((d / "r.json").string()) + " --quiet" + (s > 1 ? kQuickMorph : ""));
    ASSERT_EQ(r.code, 0) << s << ": " << r.err;
    const json j = json::parse(std::ifstream(d / "r.json"));
    EXPECT_NE(j["scale_exponent"].get<int>(), 0) << s;
    EXPECT_TRUE(j["invariants"]["ok"].get<bool>()) << s;
    // t = 0 and t = 1 span the inputs' own boxes (to float32 rounding).
    const MorphGlbContents g = read_morph_glb(glb.string());
    const Mesh A = mesh_of(a), B = mesh_of(b);
    for (const auto& [P, V] : {std::pair{&g.base, &A.V}, std::pair{&g.target, &B.V}}) {
      const Eigen::RowVector3d lo = P->colwise().minCoeff(), hi = P->colwise().maxCoeff();
      const Eigen::RowVector3d vlo = V->colwise().minCoeff(), vhi = V->colwise().maxCoeff();
      const double size = (vhi - vlo).norm();
      EXPECT_LT((lo - vlo).norm() / size, 1e-6) << s;
      EXPECT_LT((hi - vhi).norm() / size, 1e-6) << s;
    }
  }
}

TEST(CliScale, MorphBeyondFloat32IsRefusedBeforeAnyWork) {
  for (double s : {1e-50, 1e40, 1e300}) {
    const fs::path d = fresh_dir("morph_refused");
    const std::string a = scaled_obj("spot_small.obj", s, "a.obj");
    const std::string b = scaled_obj("bunny_small.obj", s, "b.obj");
    const Outcome r = run("morph " + q(a) + " " + q(b) + " -o " + q((d / "m.glb").string()) +
                          " --frames 3 --frames-dir " + q((d / "frames").string()));
    EXPECT_EQ(r.code, spheremorph::cli::kWriteFailed) << s << ": " << r.err;
    EXPECT_NE(r.err.find("OUT_OF_RANGE: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(A), for the float32 positions of"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("convert IN OUT --scale S"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("before any work"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("map A"), std::string::npos) << "no map was made: " << r.err;
    EXPECT_TRUE(fs::is_empty(d)) << s;
  }
}

TEST(CliScale, ConvertScaleBringsAMeshIntoTheFloat32Range) {
  const fs::path d = fresh_dir("convert_scale");
  const std::string big = scaled_obj("spot_small.obj", 1e40, "big.obj");
  const std::string stl = (d / "x.stl").string();
  const Outcome refused = run("convert " + q(big) + " " + q(stl));
  EXPECT_EQ(refused.code, spheremorph::cli::kWriteFailed) << refused.err;
  EXPECT_NE(refused.err.find("OUT_OF_RANGE: cannot write STL: vertex "), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find(".obj or .ply"), std::string::npos) << refused.err;
  EXPECT_TRUE(fs::is_empty(d));
  // A double format takes it as it is; --scale brings it into range.
  EXPECT_EQ(run("convert " + q(big) + " " + q((d / "x.ply").string())).code, 0);
  const Outcome scaled = run("convert " + q(big) + " " + q(stl) + " --scale 1e-40");
  ASSERT_EQ(scaled.code, 0) << scaled.err;
  const Mesh in = usable_mesh("spot_small.obj"), out = mesh_of(stl);
  ASSERT_EQ(out.V.rows(), in.V.rows());
  // The float32 of the mesh at size 1 (the STL's corners, welded, come in another order).
  EXPECT_LT((out.V.colwise().minCoeff() - in.V.colwise().minCoeff()).norm(), 1e-6);
  EXPECT_LT((out.V.colwise().maxCoeff() - in.V.colwise().maxCoeff()).norm(), 1e-6);
  // A scale must be finite and positive, and must not overflow a coordinate.
  for (const char* s : {"0", "-1", "inf", "nan", "1e400"}) {
    EXPECT_EQ(run("convert " + q(big) + " " + q((d / "y.obj").string()) + " --scale " + s).code,
              spheremorph::cli::kUsage)
        << s;
  }
  const Outcome overflow = run("convert " + q(scaled_obj("spot_small.obj", 1e300, "huge.obj")) +
                               " " + q((d / "y.obj").string()) + " --scale 1e10");
  EXPECT_EQ(overflow.code, spheremorph::cli::kUsage);
  EXPECT_NE(overflow.err.find("beyond the double range"), std::string::npos) << overflow.err;
  EXPECT_FALSE(fs::exists(d / "y.obj"));
}
