// The morph GLB: round trip through read_morph_glb (faces exact, positions within float32
// rounding), what a viewer computes (base + delta is float(PB) exactly), unit normals with their
// fallbacks, the animation and target name, deterministic bytes, atomic writes, refused inputs,
// and the Khronos glTF validator on a few files (0 errors, 0 warnings).
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "gltf_validator.h"
#include "helpers.h"
#include "merged_fixture.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/morph_export.h"

namespace spheremorph::test {
namespace {

namespace fs = std::filesystem;

/// The unit roundoff of float32: rounding x to float moves it by at most u·|x|.
constexpr double kU = 1.0 / (1 << 24);

MergedMesh sphere_morph(int levels) {
  const Mesh a = icosphere(levels);
  return merged_of(a, stretched_rotated(a.V));
}

/// The level-2 icosphere morph with vertex 0 and its ring of neighbours collapsed onto vertex 0
/// on A: every face at vertex 0 has zero area there, so its area-weighted (and angle-weighted)
/// normal is zero and the exporter must fall back to the direction from the centroid.
MergedMesh collapsed_morph(int* collapsed_vertex) {
  MergedMesh m = sphere_morph(2);
  std::set<int> ring;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    if (m.F(f, 0) == 0 || m.F(f, 1) == 0 || m.F(f, 2) == 0) {
      for (int k = 0; k < 3; ++k) ring.insert(m.F(f, k));
    }
  }
  for (const int v : ring) m.PA.row(v) = m.PA.row(0);
  *collapsed_vertex = 0;
  return m;
}

/// A tinygltf model of GLB bytes (our own files: the test trusts their layout).
tinygltf::Model load_model(const std::string& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn,
                                          reinterpret_cast<const unsigned char*>(bytes.data()),
                                          static_cast<unsigned int>(bytes.size())))
      << err;
  return model;
}

/// The float32 values of an accessor of a tightly packed float view.
std::vector<float> floats_of(const tinygltf::Model& model, int accessor) {
  const tinygltf::Accessor& acc = model.accessors.at(static_cast<std::size_t>(accessor));
  EXPECT_EQ(acc.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(acc.bufferView));
  const std::size_t n = acc.count * static_cast<std::size_t>(tinygltf::GetNumComponentsInType(
                                        static_cast<std::uint32_t>(acc.type)));
  std::vector<float> out(n);
  std::memcpy(out.data(), model.buffers.at(0).data.data() + view.byteOffset + acc.byteOffset,
              n * sizeof(float));
  return out;
}

TEST(MorphGlb, RoundTripGivesBackFacesAndBothSurfaces) {
  const MergedMesh m = sphere_morph(3);
  const std::string path = (temp_dir() / "round_trip.glb").string();
  MorphGlbOptions options;
  options.target_name = "stretched sphere";
  write_morph_glb(path, m, options);
  const MorphGlbContents c = read_morph_glb(path);

  EXPECT_EQ(c.F, m.F);
  EXPECT_EQ(c.target_name, "stretched sphere");
  EXPECT_EQ(c.animations, 1);
  ASSERT_EQ(c.base.rows(), m.PA.rows());
  ASSERT_EQ(c.target.rows(), m.PB.rows());
  for (Eigen::Index v = 0; v < m.PA.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      const double pa = m.PA(v, k), pb = m.PB(v, k);
      const double pa_f = static_cast<float>(pa), pb_f = static_cast<float>(pb);
      // base = float(PA): one rounding.
      ASSERT_LE(std::fabs(c.base(v, k) - pa), kU * std::fabs(pa)) << v;
      // target = base + delta (in double), delta = float(PB) - float(PA) rounded once to
      // float32: off by <= u·|float(PB) - float(PA)| from float(PB), which is within u·|PB| of
      // PB; the double difference and sum add at most 2^-53 of their sizes each.
      const double bound = kU * std::fabs(pb) + kU * std::fabs(pb_f - pa_f) +
                           0x1p-52 * (std::fabs(pb_f - pa_f) + std::fabs(pb_f));
      ASSERT_LE(std::fabs(c.target(v, k) - pb), bound) << v;
    }
  }
}

TEST(MorphGlb, ViewerSumOfBaseAndDeltaIsFloatOfB) {
  const MergedMesh m = sphere_morph(3);
  const tinygltf::Model model = load_model(encode_morph_glb(m).joined());
  ASSERT_EQ(model.meshes.size(), 1u);
  const tinygltf::Primitive& prim = model.meshes[0].primitives.at(0);
  const std::vector<float> base = floats_of(model, prim.attributes.at("POSITION"));
  const std::vector<float> delta = floats_of(model, prim.targets.at(0).at("POSITION"));
  ASSERT_EQ(base.size(), static_cast<std::size_t>(m.PB.size()));
  std::size_t exact_cases = 0;
  for (Eigen::Index v = 0; v < m.PB.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      const float a = base[static_cast<std::size_t>(v) * 3 + k];
      const float d = delta[static_cast<std::size_t>(v) * 3 + k];
      const float b = static_cast<float>(m.PB(v, k));
      const float sum = a + d;  // as a GPU computes it
      // d is b - a rounded once (<= u·|b - a| off), and the float sum rounds once more
      // (<= u·|sum|); the difference in double adds at most 2^-53·|b - a|.
      const double diff = std::fabs(double{b} - double{a});
      ASSERT_LE(std::fabs(double{sum} - double{b}),
                kU * diff * (1 + kU) + kU * (std::fabs(double{b}) + kU * diff) + 0x1p-53 * diff)
          << v;
      // Where a and b are within a factor of 2 of each other (same sign), b - a is a float32
      // (Sterbenz), so the viewer's sum is float(PB) exactly.
      if ((a > 0 && b > 0) || (a < 0 && b < 0)) {
        const float lo = std::min(std::fabs(a), std::fabs(b)),
                    hi = std::max(std::fabs(a), std::fabs(b));
        if (hi <= 2 * lo) {
          ++exact_cases;
          ASSERT_EQ(sum, b) << v;
        }
      }
    }
  }
  EXPECT_GT(exact_cases, static_cast<std::size_t>(m.PB.size()) / 10);  // the check has cases
}

TEST(MorphGlb, NormalsAreUnitAndFollowTheSurface) {
  const MergedMesh m = sphere_morph(3);
  const tinygltf::Model model = load_model(encode_morph_glb(m).joined());
  const tinygltf::Primitive& prim = model.meshes.at(0).primitives.at(0);
  const std::vector<float> n = floats_of(model, prim.attributes.at("NORMAL"));
  const std::vector<float> dn = floats_of(model, prim.targets.at(0).at("NORMAL"));
  // Each component of a unit vector rounded to float32 moves by <= u, so the length by <= u;
  // the double normalisation before adds a few 2^-53.
  const double tol = kU + 0x1p-50;
  for (Eigen::Index v = 0; v < m.PA.rows(); ++v) {
    const auto i = static_cast<std::size_t>(v) * 3;
    const Eigen::Vector3d na(n[i], n[i + 1], n[i + 2]);
    const Eigen::Vector3d nb(float(n[i] + dn[i]), float(n[i + 1] + dn[i + 1]),
                             float(n[i + 2] + dn[i + 2]));
    ASSERT_NEAR(na.norm(), 1.0, tol) << v;
    // B's normal is base + delta in float32: delta is off by <= u·|delta| per component and
    // the sum rounds once more (<= u·|sum|), besides the rounding of B's own unit normal.
    const Eigen::Vector3d delta(dn[i], dn[i + 1], dn[i + 2]);
    ASSERT_NEAR(nb.norm(), 1.0, kU * (2 + delta.norm()) * (1 + kU) + 0x1p-50) << v;
    // On the unit icosphere the normal is close to the position's direction; on B (a linear
    // image of A) it is the inverse-transpose image of A's normal, up to the facets' tilt.
    ASSERT_GT(na.dot(m.PA.row(v).transpose().normalized()), 0.99) << v;
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Eigen::Matrix3d M = R * Eigen::Vector3d(2, 0.5, 1.3).asDiagonal();
    const Eigen::Vector3d expected = (M.inverse().transpose() * na).normalized();
    ASSERT_GT(nb.dot(expected), 0.98) << v;
  }
}

TEST(MorphGlb, ZeroAreaVertexGetsTheCentroidDirection) {
  int v0 = -1;
  const MergedMesh m = collapsed_morph(&v0);
  const tinygltf::Model model = load_model(encode_morph_glb(m).joined());
  const std::vector<float> n =
      floats_of(model, model.meshes.at(0).primitives.at(0).attributes.at("NORMAL"));
  const Eigen::Vector3d got(n[3 * v0], n[3 * v0 + 1], n[3 * v0 + 2]);
  const Eigen::Vector3d centroid = m.PA.colwise().mean().transpose();
  const Eigen::Vector3d expected = (m.PA.row(v0).transpose() - centroid).normalized();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got(k), expected(k), kU + 0x1p-50);
  for (std::size_t i = 0; i < n.size(); i += 3) {
    ASSERT_NEAR(Eigen::Vector3d(n[i], n[i + 1], n[i + 2]).norm(), 1.0, kU + 0x1p-50) << i / 3;
  }
}

TEST(MorphGlb, AnimationPlaysZeroOneZeroOnTheNode) {
  const MergedMesh m = sphere_morph(1);
  MorphGlbOptions options;
  options.seconds = 3.0;
  options.mesh_name = "spheres";
  const tinygltf::Model model = load_model(encode_morph_glb(m, options).joined());
  ASSERT_EQ(model.meshes.size(), 1u);
  const tinygltf::Mesh& mesh = model.meshes[0];
  EXPECT_EQ(mesh.name, "spheres");
  EXPECT_EQ(mesh.weights, std::vector<double>{0.0});
  ASSERT_EQ(mesh.primitives.size(), 1u);
  EXPECT_EQ(mesh.primitives[0].mode, TINYGLTF_MODE_TRIANGLES);
  EXPECT_EQ(model.accessors.at(static_cast<std::size_t>(mesh.primitives[0].indices)).componentType,
            TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  ASSERT_TRUE(mesh.extras.IsObject());
  ASSERT_TRUE(mesh.extras.Get("targetNames").IsArray());
  EXPECT_EQ(mesh.extras.Get("targetNames").Get(0).Get<std::string>(), "B");
  ASSERT_EQ(model.nodes.size(), 1u);
  EXPECT_EQ(model.nodes[0].mesh, 0);
  ASSERT_EQ(model.scenes.size(), 1u);
  EXPECT_EQ(model.scenes[0].nodes, std::vector<int>{0});
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::Animation& anim = model.animations[0];
  ASSERT_EQ(anim.channels.size(), 1u);
  ASSERT_EQ(anim.samplers.size(), 1u);
  EXPECT_EQ(anim.channels[0].target_node, 0);
  EXPECT_EQ(anim.channels[0].target_path, "weights");
  EXPECT_EQ(anim.samplers[0].interpolation, "LINEAR");
  EXPECT_EQ(floats_of(model, anim.samplers[0].input), (std::vector<float>{0.0f, 1.5f, 3.0f}));
  EXPECT_EQ(floats_of(model, anim.samplers[0].output), (std::vector<float>{0.0f, 1.0f, 0.0f}));
  // glTF requires min/max on animation inputs and on every POSITION accessor.
  const tinygltf::Accessor& input =
      model.accessors.at(static_cast<std::size_t>(anim.samplers[0].input));
  EXPECT_EQ(input.minValues, std::vector<double>{0.0});
  EXPECT_EQ(input.maxValues, std::vector<double>{3.0});
  for (const int a : {mesh.primitives[0].attributes.at("POSITION"),
                      mesh.primitives[0].targets.at(0).at("POSITION")}) {
    EXPECT_EQ(model.accessors.at(static_cast<std::size_t>(a)).minValues.size(), 3u);
    EXPECT_EQ(model.accessors.at(static_cast<std::size_t>(a)).maxValues.size(), 3u);
  }
}

TEST(MorphGlb, BytesAreDeterministicAndTheFileHoldsThem) {
  const MergedMesh m = sphere_morph(3);
  const std::string first = encode_morph_glb(m).joined();
  const std::string second = encode_morph_glb(sphere_morph(3)).joined();
  EXPECT_EQ(first, second);
  const std::string path = (temp_dir() / "deterministic.glb").string();
  write_morph_glb(path, m);
  const std::string file = read_file(path);
  EXPECT_EQ(file, first);
}

TEST(MorphGlb, BaseIsWhatThePlainGltfReaderSees) {
  const MergedMesh m = sphere_morph(2);
  const std::string path = (temp_dir() / "plain_reader.glb").string();
  write_morph_glb(path, m);
  const Mesh base = to_mesh(read_soup(path));
  const MorphGlbContents c = read_morph_glb(path);
  EXPECT_EQ(base.F, c.F);
  EXPECT_EQ(base.V, c.base);
}

TEST(MorphGlb, WritingIntoAMissingFolderFailsAndLeavesNothing) {
  const fs::path dir = temp_dir() / "missing_folder";
  const std::string path = (dir / "out.glb").string();
  const Error e = test::thrown_error([&] { write_morph_glb(path, sphere_morph(1)); });
  EXPECT_EQ(e.code(), ErrorCode::Io) << e.what();
  EXPECT_FALSE(fs::exists(dir));
}

TEST(MorphGlb, FailedWriteKeepsNoPartialFile) {
  // A folder in place of the file: the rename fails and the temporary file must be gone.
  const fs::path dir = temp_dir() / "blocked";
  fs::create_directories(dir / "out.glb");
  const Error e =
      test::thrown_error([&] { write_morph_glb((dir / "out.glb").string(), sphere_morph(1)); });
  EXPECT_EQ(e.code(), ErrorCode::Io) << e.what();
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u);  // only the folder that was there
}

TEST(MorphGlb, BadInputsAreRefused) {
  const MergedMesh good = sphere_morph(1);
  auto code_for = [](const MergedMesh& m, const MorphGlbOptions& o = {}) {
    return test::thrown_error([&] { encode_morph_glb(m, o); }).code();
  };
  EXPECT_EQ(code_for(MergedMesh{}), ErrorCode::InvalidArgument);
  MergedMesh nan = good;
  nan.PB(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(code_for(nan), ErrorCode::InvalidArgument);
  MergedMesh huge = good;
  huge.PA(2, 0) = 1e39;  // finite as a double, not as a float32
  EXPECT_EQ(code_for(huge), ErrorCode::InvalidArgument);
  MergedMesh far = good;  // each end fits float32, their difference does not
  far.PA(2, 0) = -3e38;
  far.PB(2, 0) = 3e38;
  EXPECT_EQ(code_for(far), ErrorCode::InvalidArgument);
  MergedMesh index = good;
  index.F(4, 2) = static_cast<int>(good.PA.rows());
  EXPECT_EQ(code_for(index), ErrorCode::InvalidArgument);
  MergedMesh rows = good;
  rows.PB.conservativeResize(rows.PB.rows() - 1, 3);
  EXPECT_EQ(code_for(rows), ErrorCode::InvalidArgument);
  for (const double s : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity(), 1e-45}) {
    MorphGlbOptions o;
    o.seconds = s;
    EXPECT_EQ(code_for(good, o), ErrorCode::InvalidArgument) << s;
  }
}

/// Options with every viewer attribute: the sphere, and region ids that differ between A and B.
MorphGlbOptions viewer_options(const MergedMesh& m, Eigen::VectorXi* region_a = nullptr) {
  const auto n = static_cast<Eigen::Index>(m.PA.rows());
  Eigen::VectorXi ra(n), rb(n);
  for (Eigen::Index v = 0; v < n; ++v) ra(v) = m.PA(v, 0) > 0 ? 1 : 0, rb(v) = v % 7;
  if (region_a) *region_a = ra;
  MorphGlbOptions o;
  o.sphere = true;
  // merged_of puts every vertex at a corner of its face: the corner's own region comes back.
  o.region_a = merged_vertex_regions(m.face_a, m.bary_a, m.F, ra);
  o.region_b = merged_vertex_regions(m.face_b, m.bary_b, m.F, rb);
  return o;
}

TEST(MorphGlb, ViewerAttributesRoundTripAndStayOptional) {
  const MergedMesh m = sphere_morph(2);
  Eigen::VectorXi ra;
  const MorphGlbOptions o = viewer_options(m, &ra);
  for (Eigen::Index v = 0; v < ra.size(); ++v) ASSERT_EQ(o.region_a[v], ra(v)) << v;
  const std::string path = (temp_dir() / "viewer_attributes.glb").string();
  write_morph_glb(path, m, o);
  const MorphGlbContents c = read_morph_glb(path);
  ASSERT_EQ(c.sphere.rows(), m.S.rows());
  EXPECT_LE((c.sphere - m.S).cwiseAbs().maxCoeff(), kU);
  EXPECT_EQ(c.region_a, o.region_a);
  EXPECT_EQ(c.region_b, o.region_b);
  // The base and the target are those of the plain file.
  const MorphGlbContents plain =
      read_morph_glb(write_temp("viewer_plain.glb", encode_morph_glb(m).joined()));
  EXPECT_EQ(plain.sphere.rows(), 0);
  EXPECT_TRUE(plain.region_a.empty() && plain.region_b.empty());
  EXPECT_EQ(plain.base, c.base);
  EXPECT_EQ(plain.target, c.target);
}

TEST(MorphGlb, ViewerAttributesOfTheWrongSizeAreRefused) {
  const MergedMesh m = sphere_morph(1);
  MorphGlbOptions o = viewer_options(m);
  o.region_b.pop_back();
  EXPECT_EQ(test::thrown_error([&] { encode_morph_glb(m, o); }).code(), ErrorCode::InvalidArgument);
  o = viewer_options(m);
  o.region_a[0] = -1;
  EXPECT_EQ(test::thrown_error([&] { encode_morph_glb(m, o); }).code(), ErrorCode::InvalidArgument);
  MergedMesh no_sphere = m;
  no_sphere.S.resize(0, 3);
  o = MorphGlbOptions{};
  o.sphere = true;
  EXPECT_EQ(test::thrown_error([&] { encode_morph_glb(no_sphere, o); }).code(),
            ErrorCode::InvalidArgument);
  // A region list naming a corner without a region.
  EXPECT_EQ(test::thrown_error([&] {
              merged_vertex_regions(m.face_a, m.bary_a, m.F, Eigen::VectorXi::Zero(3));
            }).code(),
            ErrorCode::InvalidArgument);
}

/// K − 1 in-between shapes at t = k / K, the linear blend pushed outwards by 10% at its middle
/// (so that they are not what a linear cross-fade of A and B would give).
MorphGlbOptions inbetween_options(const MergedMesh& m, int K) {
  MorphGlbOptions o;
  for (int k = 1; k < K; ++k) {
    const double t = static_cast<double>(k) / K;
    o.inbetween_times.push_back(t);
    o.inbetweens.push_back(((1 - t) * m.PA + t * m.PB) * (1 + 0.4 * t * (1 - t)));
  }
  return o;
}

TEST(MorphGlb, InbetweenShapesBecomeTargetsPlayedInOrderAndBack) {
  const MergedMesh m = sphere_morph(1);
  MorphGlbOptions options = inbetween_options(m, 4);
  options.seconds = 4.0;
  const std::string bytes = encode_morph_glb(m, options).joined();
  const tinygltf::Model model = load_model(bytes);
  const tinygltf::Mesh& mesh = model.meshes.at(0);
  ASSERT_EQ(mesh.primitives.at(0).targets.size(), 4u);  // three in-betweens and B
  EXPECT_EQ(mesh.weights, std::vector<double>(4, 0.0));
  // Target 0 is B (a tool that knows one target shows A -> B), the in-betweens follow.
  const tinygltf::Value& names = mesh.extras.Get("targetNames");
  ASSERT_EQ(names.ArrayLen(), 4u);
  EXPECT_EQ(names.Get(0).Get<std::string>(), "B");
  EXPECT_EQ(names.Get(1).Get<std::string>(), "t=0.25");
  EXPECT_EQ(names.Get(3).Get<std::string>(), "t=0.75");
  const tinygltf::Value& times = mesh.extras.Get("targetTimes");
  ASSERT_EQ(times.ArrayLen(), 4u);
  const double want_times[4] = {1, 0.25, 0.5, 0.75};
  for (int k = 0; k < 4; ++k) EXPECT_EQ(times.Get(k).GetNumberAsDouble(), want_times[k]) << k;
  // Keys at each shape's time over the first half, then back: A, 1, 2, 3, B, 3, 2, 1, A.
  const tinygltf::AnimationSampler& sampler = model.animations.at(0).samplers.at(0);
  EXPECT_EQ(floats_of(model, sampler.input),
            (std::vector<float>{0, 0.5f, 1, 1.5f, 2, 2.5f, 3, 3.5f, 4}));
  const std::vector<float> w = floats_of(model, sampler.output);
  ASSERT_EQ(w.size(), 9u * 4u);
  const int shape_of_key[9] = {0, 1, 2, 3, 4, 3, 2, 1, 0};
  const int shape_of_target[4] = {4, 1, 2, 3};
  for (int key = 0; key < 9; ++key) {
    for (int target = 0; target < 4; ++target)
      EXPECT_EQ(w[static_cast<std::size_t>(key * 4 + target)],
                shape_of_key[key] == shape_of_target[target] ? 1.0f : 0.0f)
          << key << " " << target;
  }
  // The first target alone is B: what a tool that knows one target shows.
  {
    const tinygltf::Primitive& prim = mesh.primitives.at(0);
    const std::vector<float> base = floats_of(model, prim.attributes.at("POSITION"));
    const std::vector<float> delta = floats_of(model, prim.targets.at(0).at("POSITION"));
    ASSERT_EQ(base.size(), static_cast<std::size_t>(3 * m.vertex_count()));
    ASSERT_EQ(delta.size(), base.size());
    double off = 0;
    for (std::size_t i = 0; i < base.size(); ++i)
      off = std::max(off, std::abs(double{base[i]} + delta[i] - m.PB(i / 3, i % 3)));
    EXPECT_LT(off, 1e-5);
  }
  // Read back: every target as a shape, in the order of their times, the last B.
  const std::string path = write_temp("inbetweens.glb", std::string(bytes.begin(), bytes.end()));
  const MorphGlbContents c = read_morph_glb(path);
  ASSERT_EQ(c.targets.size(), 4u);
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_LT((c.targets[k] - options.inbetweens[k]).cwiseAbs().maxCoeff(), 1e-5) << k;
  EXPECT_EQ(c.target, c.targets.back());
  EXPECT_LT((c.target - m.PB).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_EQ(c.target_name, "B");
  // Refused: times and shapes that do not match, times out of order or out of (0, 1).
  MorphGlbOptions bad = options;
  bad.inbetween_times.pop_back();
  EXPECT_EQ(test::thrown_error([&] { encode_morph_glb(m, bad); }).code(),
            ErrorCode::InvalidArgument);
  bad = options;
  std::swap(bad.inbetween_times[0], bad.inbetween_times[1]);
  EXPECT_EQ(test::thrown_error([&] { encode_morph_glb(m, bad); }).code(),
            ErrorCode::InvalidArgument);
  bad = options;
  bad.inbetween_times.back() = 1.0;
  EXPECT_EQ(test::thrown_error([&] { encode_morph_glb(m, bad); }).code(),
            ErrorCode::InvalidArgument);
  bad = options;
  bad.inbetweens[1] = m.PA.topRows(3);
  EXPECT_EQ(test::thrown_error([&] { encode_morph_glb(m, bad); }).code(),
            ErrorCode::InvalidArgument);
}

TEST(MorphGlb, ThePiecesAreTheFileAndItsDataIsNotCopied) {
  const MergedMesh m = sphere_morph(2);
  const GlbBytes bytes = encode_morph_glb(m);
  // The head ends with the BIN chunk's header: its length field is the data's padded length, and
  // the file's length field is the length of the three pieces.
  ASSERT_GE(bytes.head.size(), 28u);
  EXPECT_EQ(bytes.head.size() % 4, 0u);
  const auto u32_at = [&](std::size_t at) {
    std::uint32_t x = 0;
    for (int k = 3; k >= 0; --k) x = x << 8 | static_cast<unsigned char>(bytes.head[at + k]);
    return x;
  };
  EXPECT_EQ(u32_at(8), bytes.size());
  EXPECT_EQ(u32_at(bytes.head.size() - 8), bytes.bin.size() + bytes.tail.size());
  EXPECT_EQ(u32_at(bytes.head.size() - 4), 0x004E4942u);
  EXPECT_EQ((bytes.bin.size() + bytes.tail.size()) % 4, 0u);
  const std::string path = (temp_dir() / "pieces.glb").string();
  write_morph_glb(path, m);
  EXPECT_EQ(read_file(path), bytes.joined());
  EXPECT_EQ(read_morph_glb(path).F, m.F);
}

TEST(MorphGlb, ReadingRefusesWhatIsNotAMorph) {
  EXPECT_EQ(test::thrown_error([] { read_morph_glb((temp_dir() / "absent.glb").string()); }).code(),
            ErrorCode::Io);
  const std::string plain = (temp_dir() / "plain.glb").string();
  write_mesh(plain, icosphere(1));  // a GLB without a morph target
  EXPECT_EQ(test::thrown_error([&] { read_morph_glb(plain); }).code(), ErrorCode::BadHeader);
  const std::string bytes = encode_morph_glb(sphere_morph(1)).joined();
  const std::string cut = write_temp("cut.glb", bytes.substr(0, bytes.size() / 2));
  EXPECT_EQ(test::thrown_error([&] { read_morph_glb(cut); }).code(), ErrorCode::Truncated);
}

TEST(MorphGlb, KhronosValidatorFindsNoErrorsAndNoWarnings) {
  int v0 = -1;
  const std::vector<std::pair<std::string, MergedMesh>> cases = {
      {"validator_icosphere3.glb", sphere_morph(3)},
      {"validator_icosphere6.glb", sphere_morph(6)},  // 40962 vertices
      {"validator_collapsed.glb", collapsed_morph(&v0)},
  };
  std::vector<std::string> files;
  for (const auto& [name, m] : cases) {
    files.push_back((temp_dir() / name).string());
    write_morph_glb(files.back(), m);
  }
  // With the viewer's custom attributes too, and with in-between shapes (an arap morph's).
  files.push_back((temp_dir() / "validator_viewer_attributes.glb").string());
  write_morph_glb(files.back(), cases[0].second, viewer_options(cases[0].second));
  files.push_back((temp_dir() / "validator_inbetweens.glb").string());
  write_morph_glb(files.back(), cases[0].second, inbetween_options(cases[0].second, 3));
  const ValidatorRun run = expect_valid_gltf(files);
  for (const nlohmann::json& r : run.reports) {
    // Infos and hints are allowed; they are printed so that a change in them is noticed.
    for (const nlohmann::json& msg : r.value("messages", nlohmann::json::array()))
      std::cout << r.value("file", "") << ": " << msg.dump() << "\n";
  }
}

}  // namespace
}  // namespace spheremorph::test
