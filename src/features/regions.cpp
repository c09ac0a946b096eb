// regions.cpp: the feature regions (paper §5): region growing on the concavity intensity and the
// surface normal, then the merge of small regions.
//
// The paper grows regions on "rapid variations of the surface normal and the concavity
// intensity". Our reading, scale-invariant by construction (docs/features.md):
// - a face's intensity is the mean I of its corners; a face with I ≥ τ = concavity_threshold ×
//   √area seeds a concave region, which grows over every neighbour with I ≥ τ / 2 (hysteresis,
//   so a region's boundary is where I falls quickly, not a noisy level set);
// - the faces left over form the convex regions, the connected pieces between the concave ones;
// - no region grows across a crease, an edge whose faces' normals differ by more than
//   crease_angle_deg (a rapid variation of the normal);
// - a region under min_region_share of the area joins the neighbour it shares the longest
//   boundary with, smallest first, until none is left.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <queue>
#include <tuple>

#include "core/mesh_adjacency.h"
#include "features/steps.h"

namespace spheremorph::detail {

Surface surface_of(const Mesh& mesh) {
  const Eigen::MatrixX3d& V = mesh.V;
  const Eigen::MatrixX3i& F = mesh.F;
  Surface s;
  s.face_area.resize(F.rows());
  s.face_normal.resize(F.rows(), 3);
  s.vertex_area = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d n =
        (V.row(F(f, 1)) - V.row(F(f, 0))).cross(V.row(F(f, 2)) - V.row(F(f, 0))).transpose();
    const double twice = n.norm();
    s.face_area[f] = 0.5 * twice;
    s.face_normal.row(f) =
        twice > 0 ? Eigen::RowVector3d(n.transpose() / twice) : Eigen::RowVector3d(0, 0, 0);
    for (int k = 0; k < 3; ++k) s.vertex_area[F(f, k)] += s.face_area[f] / 3;
  }
  s.area = s.face_area.sum();
  const MeshAdjacency adj = mesh_adjacency(F, V.rows());
  s.across = adj.neighbour;
  std::vector<std::int32_t> degree(static_cast<std::size_t>(V.rows()) + 1, 0);
  for (const auto& [a, b] : adj.edges) {
    ++degree[static_cast<std::size_t>(a) + 1];
    ++degree[static_cast<std::size_t>(b) + 1];
  }
  s.offset.assign(degree.size(), 0);
  for (std::size_t v = 1; v < degree.size(); ++v) s.offset[v] = s.offset[v - 1] + degree[v];
  s.neighbour.assign(static_cast<std::size_t>(s.offset.back()), 0);
  std::vector<std::int32_t> fill(s.offset.begin(), s.offset.end() - 1);
  for (const auto& [a, b] : adj.edges) {
    s.neighbour[static_cast<std::size_t>(fill[a]++)] = b;
    s.neighbour[static_cast<std::size_t>(fill[b]++)] = a;
  }
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    std::sort(s.neighbour.begin() + s.offset[v], s.neighbour.begin() + s.offset[v + 1]);
  }
  return s;
}

namespace {

/// Grows one region from `seed` over faces not yet labelled for which `joins` holds, never
/// across a crease.
template <typename Joins>
void grow(std::int32_t seed, std::int32_t label, const Surface& s, double crease_cos,
          std::vector<std::int32_t>& region, Joins joins) {
  std::queue<std::int32_t> todo;
  region[static_cast<std::size_t>(seed)] = label;
  todo.push(seed);
  while (!todo.empty()) {
    const std::int32_t f = todo.front();
    todo.pop();
    for (int j = 0; j < 3; ++j) {
      const std::int32_t g = s.across[3 * static_cast<std::size_t>(f) + j];
      if (region[static_cast<std::size_t>(g)] >= 0 || !joins(g)) continue;
      if (s.face_normal.row(f).dot(s.face_normal.row(g)) < crease_cos) continue;
      region[static_cast<std::size_t>(g)] = label;
      todo.push(g);
    }
  }
}

}  // namespace

Eigen::VectorXi face_regions(const Mesh& mesh, const Surface& s, const Eigen::VectorXd& intensity,
                             const FeatureOptions& options, std::vector<bool>& concave) {
  const Eigen::MatrixX3i& F = mesh.F;
  const std::size_t nf = static_cast<std::size_t>(F.rows());
  const double tau = options.concavity_threshold * std::sqrt(s.area);
  const double crease_cos = std::cos(options.crease_angle_deg * std::numbers::pi / 180);
  Eigen::VectorXd face_intensity(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    face_intensity[f] = (intensity[F(f, 0)] + intensity[F(f, 1)] + intensity[F(f, 2)]) / 3;
  }

  // Growth: concave regions first (seeds in face order), then the convex pieces between them.
  std::vector<std::int32_t> region(nf, -1);
  std::vector<bool> grown_concave;
  std::int32_t count = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    if (region[f] >= 0 || face_intensity[static_cast<Eigen::Index>(f)] < tau) continue;
    grow(static_cast<std::int32_t>(f), count++, s, crease_cos, region,
         [&](std::int32_t g) { return face_intensity[g] >= tau / 2; });
    grown_concave.push_back(true);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    if (region[f] >= 0) continue;
    grow(static_cast<std::int32_t>(f), count++, s, crease_cos, region,
         [](std::int32_t) { return true; });
    grown_concave.push_back(false);
  }

  // Region areas and the boundary length between each pair of neighbouring regions.
  std::vector<double> area(static_cast<std::size_t>(count), 0.0);
  std::vector<std::map<std::int32_t, double>> boundary(static_cast<std::size_t>(count));
  for (std::size_t f = 0; f < nf; ++f) {
    area[static_cast<std::size_t>(region[f])] += s.face_area[static_cast<Eigen::Index>(f)];
    for (int j = 0; j < 3; ++j) {
      const std::int32_t g = s.across[3 * f + j];
      const std::int32_t r = region[f], q = region[static_cast<std::size_t>(g)];
      if (r == q) continue;
      const Eigen::Index fi = static_cast<Eigen::Index>(f);
      const double length = (mesh.V.row(F(fi, (j + 1) % 3)) - mesh.V.row(F(fi, j))).norm();
      boundary[static_cast<std::size_t>(r)][q] += length;  // each side counts its own half-edge
    }
  }

  // Merge, smallest first, each small region into the neighbour with the longest shared boundary
  // (ties: the larger neighbour, then the lower id).
  std::vector<std::int32_t> parent(static_cast<std::size_t>(count));
  for (std::int32_t r = 0; r < count; ++r) parent[static_cast<std::size_t>(r)] = r;
  using Entry = std::tuple<double, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::int32_t r = 0; r < count; ++r) queue.emplace(area[static_cast<std::size_t>(r)], r);
  const double min_area = options.min_region_share * s.area;
  while (!queue.empty()) {
    const auto [a, r] = queue.top();
    queue.pop();
    const std::size_t ri = static_cast<std::size_t>(r);
    if (parent[ri] != r || a != area[ri]) continue;  // merged away, or a stale entry
    if (a >= min_area) break;
    if (boundary[ri].empty()) break;  // the whole mesh is one region
    std::int32_t into = -1;
    double best = -1;
    for (const auto& [q, length] : boundary[ri]) {
      const std::size_t qi = static_cast<std::size_t>(q);
      if (length > best || (length == best && area[qi] > area[static_cast<std::size_t>(into)])) {
        best = length;
        into = q;
      }
    }
    const std::size_t ii = static_cast<std::size_t>(into);
    if (area[ri] > area[ii]) grown_concave[ii] = grown_concave[ri];
    area[ii] += area[ri];
    for (const auto& [q, length] : boundary[ri]) {
      const std::size_t qi = static_cast<std::size_t>(q);
      boundary[qi].erase(r);
      if (q == into) continue;
      boundary[ii][q] += length;
      boundary[qi][into] += length;
    }
    boundary[ii].erase(r);
    boundary[ri].clear();
    parent[ri] = into;
    queue.emplace(area[ii], into);
  }
  auto root = [&](std::int32_t r) {
    while (parent[static_cast<std::size_t>(r)] != r) r = parent[static_cast<std::size_t>(r)];
    return r;
  };

  // Number the surviving regions largest first (ties: the lower first face).
  std::vector<std::int32_t> first_face(static_cast<std::size_t>(count), -1);
  for (std::size_t f = 0; f < nf; ++f) {
    region[f] = root(region[f]);
    if (first_face[static_cast<std::size_t>(region[f])] < 0) {
      first_face[static_cast<std::size_t>(region[f])] = static_cast<std::int32_t>(f);
    }
  }
  std::vector<std::int32_t> alive;
  for (std::int32_t r = 0; r < count; ++r) {
    if (parent[static_cast<std::size_t>(r)] == r) alive.push_back(r);
  }
  std::sort(alive.begin(), alive.end(), [&](std::int32_t x, std::int32_t y) {
    const std::size_t xi = static_cast<std::size_t>(x), yi = static_cast<std::size_t>(y);
    if (area[xi] != area[yi]) return area[xi] > area[yi];
    return first_face[xi] < first_face[yi];
  });
  std::vector<std::int32_t> number(static_cast<std::size_t>(count), -1);
  concave.assign(alive.size(), false);
  for (std::size_t i = 0; i < alive.size(); ++i) {
    number[static_cast<std::size_t>(alive[i])] = static_cast<std::int32_t>(i);
    concave[i] = grown_concave[static_cast<std::size_t>(alive[i])];
  }
  Eigen::VectorXi out(F.rows());
  for (std::size_t f = 0; f < nf; ++f) {
    out[static_cast<Eigen::Index>(f)] = number[static_cast<std::size_t>(region[f])];
  }
  return out;
}

}  // namespace spheremorph::detail
