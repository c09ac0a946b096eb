// Every ordered pair of a set of usable shared meshes, small and large, smooth and CAD-like:
// the overlay succeeds, every invariant of the merged mesh holds, the counts are those of a
// merged genus-0 triangulation, and the exported .glb passes the Khronos glTF validator.
//
// Each mesh is mapped onto the sphere once; the pairs reuse the maps. Everything runs in one
// test case because the .glb files live in this process's temp folder, where the validator
// (one node process for all of them) reads them at the end.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <string>
#include <vector>

#include "gltf_validator.h"
#include "helpers.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/morph_export.h"
#include "spheremorph/overlay/merged_check.h"
#include "spheremorph/overlay/overlay.h"
#include "spheremorph/sphere/sphere_map.h"

namespace fs = std::filesystem;
using namespace spheremorph;
using spheremorph::test::temp_dir;
using spheremorph::test::usable_mesh;
using spheremorph::test::usable_mesh_names;

namespace {

/// From 829 to 14,587 vertices: smooth scans, a bust, a hand with fingers, the armadillo's
/// limbs, and two CAD parts with sharp creases (fandisk, wingnut).
const char* const kPairMeshes[] = {"spot_small.obj", "fish.obj",    "wingnut.obj",
                                   "bunny.obj",      "penguin.obj", "max_planck.obj",
                                   "fandisk.obj",    "hand.obj",    "armadillo.obj"};

struct Mapped {
  std::string name;
  Mesh mesh;
  Eigen::MatrixX3d S;
};

/// The meshes of kPairMeshes with their certified default sphere maps, made once per process.
const std::vector<Mapped>& mapped_meshes() {
  static const std::vector<Mapped> all = [] {
    std::vector<Mapped> out;
    for (const char* name : kPairMeshes) {
      Mapped m;
      m.name = fs::path(name).stem().string();
      m.mesh = usable_mesh(name);
      const SphereMap map = map_to_sphere(m.mesh);
      EXPECT_TRUE(map.certificate.certified) << name << ": " << map.certificate.failure;
      m.S = map.S;
      out.push_back(std::move(m));
    }
    return out;
  }();
  return all;
}

}  // namespace

TEST(MorphPairs, TheSetIsUsableAndCoversSmallAndLarge) {
  const std::vector<std::string> usable = usable_mesh_names();
  for (const char* name : kPairMeshes) {
    EXPECT_NE(std::find(usable.begin(), usable.end(), name), usable.end()) << name;
  }
  EXPECT_GE(std::size(kPairMeshes), 8u);
}

TEST(MorphPairs, EveryOrderedPairMergesChecksAndValidates) {
  const std::vector<Mapped>& meshes = mapped_meshes();
  ASSERT_EQ(meshes.size(), std::size(kPairMeshes));
  const fs::path dir = temp_dir() / "pairs";
  fs::create_directories(dir);
  std::vector<std::string> written;
  for (const Mapped& a : meshes) {
    for (const Mapped& b : meshes) {
      SCOPED_TRACE(a.name + " -> " + b.name);
      Overlay o;
      try {
        o = overlay_sphere_maps(a.mesh, a.S, b.mesh, b.S);
      } catch (const Error& e) {
        ADD_FAILURE() << e.what();
        continue;
      }
      const MergedMesh& m = o.merged;
      const OverlayStats& s = o.stats;
      const MergedInvariants inv = check_merged_mesh(m, a.mesh, b.mesh);
      EXPECT_TRUE(inv.ok) << inv.failure;

      // The merged vertices are those of A and of B, coincident ones once, and the crossings.
      const std::int64_t nA = a.mesh.V.rows(), nB = b.mesh.V.rows();
      EXPECT_EQ(m.vertex_count(), nA + nB - s.coincident_vertices + s.actual.crossings);
      EXPECT_EQ(m.face_count(), 2 * m.vertex_count() - 4);
      EXPECT_EQ(s.actual.vertices, m.vertex_count());
      EXPECT_EQ(s.actual.faces, m.face_count());
      EXPECT_EQ(s.predicted.crossings,
                predict_overlay_size(a.mesh.F, a.S, b.mesh.F, b.S).crossings);
      if (&a == &b) {
        // The same map twice: every vertex coincides, nothing crosses, the merged mesh is A.
        EXPECT_EQ(s.coincident_vertices, nA);
        EXPECT_EQ(s.actual.crossings, 0);
        EXPECT_EQ(m.face_count(), a.mesh.F.rows());
      } else {
        EXPECT_GT(s.actual.crossings, 0);
      }

      std::string bytes;
      try {
        bytes = encode_morph_glb(m).joined();
      } catch (const Error& e) {
        ADD_FAILURE() << e.what();
        continue;
      }
      ASSERT_FALSE(bytes.empty());
      const std::string path = (dir / (a.name + "_" + b.name + ".glb")).string();
      write_file_atomically(path, bytes);
      written.push_back(path);
    }
  }
  ASSERT_EQ(written.size(), meshes.size() * meshes.size());

  // The Khronos validator over every file: 0 errors and 0 warnings each. Its absence is a
  // failure, not a skip: CI must run it.
  spheremorph::test::expect_valid_gltf(written);
}
