// Fuzz target: the whole pipeline on generated genus-0 meshes. The input decodes into two
// star-shaped meshes (an octahedron subdivided 0-2 times, its vertices pushed out along their
// directions by radii from the input, quantised so that ties and coplanar faces are common, then
// flattened along an axis, turned and moved): closed, manifold, genus 0 and embedded by
// construction, with at most 128 faces each. They are morphed (the sphere maps, optionally the
// feature stage, the overlay and its invariant check), interpolated (linear and arap) and exported,
// and the outcome is held to the invariants of ../shared/docs/design.md:
// - morph_meshes succeeds (a usable mesh is always mapped, overlaid and checked) and its merged
//   mesh is closed, manifold, oriented, connected, genus 0 (#F = 2 #V − 4);
// - both interpolations give PA and PB exactly at t = 0 and t = 1 and finite shapes between;
// - the .glb reads back with the merged faces, PA and PB (to float32 precision) and the shapes.
// A violation aborts (a finding).
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_input.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/subdivide.h"
#include "spheremorph/morph/interpolate.h"
#include "spheremorph/morph/interpolate_arap.h"
#include "spheremorph/morph/morph.h"
#include "spheremorph/morph/morph_export.h"

namespace {

using namespace spheremorph;

void require(bool ok) {
  if (!ok) std::abort();
}

/// A star-shaped closed mesh decoded from the input (header comment).
Mesh star_mesh(fuzz::Bytes& in) {
  Mesh m;
  m.V.resize(6, 3);
  m.V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  m.F.resize(8, 3);
  m.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  m = subdivide_midpoint(m, static_cast<int>(in.below(3)));
  const double amplitude = 3.0 * in.unit();
  const unsigned steps = 1 + in.below(8);  // radii take `steps` + 1 values: many ties
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const double r = 1 + amplitude * static_cast<double>(in.below(steps + 1)) / steps;
    m.V.row(v) = m.V.row(v).normalized() * r;
  }
  const double flatten = 0.05 + 0.95 * in.unit();
  m.V.col(in.below(3)) *= flatten;
  const Eigen::Vector3d axis(in.unit() - 0.5, in.unit() - 0.5, in.unit() + 0.01);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(6.283185307179586 * in.unit(), axis.normalized()).toRotationMatrix();
  const double scale = std::ldexp(1.0, static_cast<int>(in.below(21)) - 10);
  const Eigen::RowVector3d shift(in.unit() * 10, in.unit() * 10, in.unit() * 10);
  m.V = ((m.V * R.transpose()) * scale).rowwise() + shift;
  return m;
}

double extent(const Eigen::MatrixX3d& P) {
  return (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  const Mesh A = star_mesh(in), B = star_mesh(in);
  MorphOptions options;
  const unsigned mode = in.below(8);
  options.features = mode == 0   ? FeatureMode::Paper
                     : mode == 1 ? FeatureMode::Auto
                                 : FeatureMode::Off;
  // Fewer sweeps than by default: a fuzz run under the sanitizers must stay near a second, and
  // the invariants do not depend on how far the maps were optimised.
  options.map.optimise.max_iterations = 40;
  if (in.below(4) == 0) options.map.objective = SphereObjective::Equiareal;

  MorphResult r;
  try {
    r = morph_meshes(A, B, options);
  } catch (const Error&) {
    std::abort();  // every such mesh is usable: the pipeline must get through
  }
  const MergedMesh& m = r.overlay.merged;
  require(r.invariants.ok);
  require(m.face_count() == 2 * m.vertex_count() - 4);

  const LinearInterpolator linear(m);
  const ArapInterpolator arap(m);
  for (const Interpolator* f :
       {static_cast<const Interpolator*>(&linear), static_cast<const Interpolator*>(&arap)}) {
    require((f->positions(0.0).array() == m.PA.array()).all());
    require((f->positions(1.0).array() == m.PB.array()).all());
    require(f->positions(0.5).allFinite());
  }

  MorphGlbOptions glb;
  glb.sphere = true;
  glb.inbetween_times = {0.5};
  glb.inbetweens = {arap.positions(0.5)};
  const std::string path = "/tmp/fuzz_pipeline_" + std::to_string(::getpid()) + ".glb";
  write_morph_glb(path, m, glb);
  const MorphGlbContents back = read_morph_glb(path);
  ::unlink(path.c_str());
  require(back.F == m.F);
  require(back.targets.size() == 2);
  const double tolerance_a = 1e-6 * (extent(m.PA) + m.PA.cwiseAbs().maxCoeff());
  const double tolerance_b = 1e-6 * (extent(m.PB) + m.PB.cwiseAbs().maxCoeff());
  require((back.base - m.PA).cwiseAbs().maxCoeff() <= tolerance_a);
  require((back.target - m.PB).cwiseAbs().maxCoeff() <= tolerance_b + tolerance_a);
  return 0;
}
