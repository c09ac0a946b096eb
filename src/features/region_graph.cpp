// region_graph.cpp: the region graph of paper §5 and Figure 5: a node per region (area share,
// centroid), an edge per pair of regions that share a mesh edge, weighted by the geodesic
// distance between the regions' centroids, and the reduction that drops long edges.
//
// The reduction keeps an edge when its geodesic length is under reduce_length × √area, and
// always keeps the minimum spanning tree of geodesic lengths, so that the reduced graph stays
// connected (the paper removes "edges that correspond to large geodesic distances" and says no
// more).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <utility>

#include "features/steps.h"
#include "spheremorph/features/geodesic.h"

namespace spheremorph::detail {

void region_graph(const Mesh& mesh, const Surface& s, const Eigen::VectorXi& face_region,
                  const std::vector<bool>& concave, const Eigen::VectorXd& intensity,
                  const FeatureOptions& options, Features& out) {
  const Eigen::MatrixX3d& V = mesh.V;
  const Eigen::MatrixX3i& F = mesh.F;
  const std::size_t nr = concave.size();

  // Each vertex joins the region of its largest incident face (ties: the lower region id).
  out.region = Eigen::VectorXi::Constant(V.rows(), -1);
  Eigen::VectorXd best_area = Eigen::VectorXd::Constant(V.rows(), -1.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      const bool better = s.face_area[f] > best_area[v] ||
                          (s.face_area[f] == best_area[v] && face_region[f] < out.region[v]);
      if (better) {
        best_area[v] = s.face_area[f];
        out.region[v] = face_region[f];
      }
    }
  }

  // Nodes: area share and centroid from the faces; the centroid vertex is the region's corner
  // nearest the centroid (ties: the lower index).
  out.regions.assign(nr, FeatureRegion{});
  std::vector<Eigen::Vector3d> weighted(nr, Eigen::Vector3d::Zero());
  std::vector<double> area(nr, 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const std::size_t r = static_cast<std::size_t>(face_region[f]);
    const Eigen::Vector3d c = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3;
    weighted[r] += s.face_area[f] * c;
    area[r] += s.face_area[f];
  }
  std::vector<double> nearest(nr, std::numeric_limits<double>::infinity());
  for (std::size_t r = 0; r < nr; ++r) {
    out.regions[r].area_share = area[r] / s.area;
    out.regions[r].centroid = weighted[r] / area[r];
    out.regions[r].concave = concave[r];
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const std::size_t r = static_cast<std::size_t>(face_region[f]);
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      const double d = (V.row(v).transpose() - out.regions[r].centroid).squaredNorm();
      if (d < nearest[r] || (d == nearest[r] && v < out.regions[r].centroid_vertex)) {
        nearest[r] = d;
        out.regions[r].centroid_vertex = v;
      }
    }
  }
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    FeatureRegion& node = out.regions[static_cast<std::size_t>(out.region[v])];
    ++node.vertex_count;
    node.max_intensity = std::max(node.max_intensity, intensity[v]);
  }

  // Edges: region pairs across mesh edges.
  std::set<std::pair<std::int32_t, std::int32_t>> pairs;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int j = 0; j < 3; ++j) {
      const std::int32_t g = s.across[3 * static_cast<std::size_t>(f) + j];
      const std::int32_t a = face_region[f], b = face_region[g];
      if (a < b) pairs.emplace(a, b);
    }
  }
  out.edges.clear();
  if (pairs.empty()) return;

  // Geodesics from each region's centroid vertex that has an edge (one factorisation for all).
  const HeatGeodesic heat(mesh);
  std::vector<Eigen::VectorXd> from(nr);
  for (const auto& [a, b] : pairs) {
    if (from[static_cast<std::size_t>(a)].size() == 0) {
      from[static_cast<std::size_t>(a)] = heat.distances(out.regions[a].centroid_vertex);
    }
  }
  for (const auto& [a, b] : pairs) {
    RegionEdge e;
    e.a = a;
    e.b = b;
    e.geodesic = from[static_cast<std::size_t>(a)][out.regions[b].centroid_vertex];
    e.kept = false;
    out.edges.push_back(e);
  }

  // The reduction: short edges, and the minimum spanning tree (Kruskal, ties by (a, b)).
  const double keep_below = options.reduce_length * std::sqrt(s.area);
  std::vector<std::size_t> by_length(out.edges.size());
  std::iota(by_length.begin(), by_length.end(), 0);
  std::stable_sort(by_length.begin(), by_length.end(), [&](std::size_t x, std::size_t y) {
    return out.edges[x].geodesic < out.edges[y].geodesic;
  });
  std::vector<std::int32_t> parent(nr);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::int32_t r) {
    while (parent[static_cast<std::size_t>(r)] != r) {
      r = parent[static_cast<std::size_t>(r)] = parent[static_cast<std::size_t>(parent[r])];
    }
    return r;
  };
  for (const std::size_t i : by_length) {
    RegionEdge& e = out.edges[i];
    const std::int32_t ra = root(e.a), rb = root(e.b);
    if (ra != rb) {
      parent[static_cast<std::size_t>(ra)] = rb;
      e.kept = true;
    }
    if (e.geodesic < keep_below) e.kept = true;
  }
  for (const RegionEdge& e : out.edges) {
    if (!e.kept) continue;
    ++out.regions[static_cast<std::size_t>(e.a)].degree;
    ++out.regions[static_cast<std::size_t>(e.b)].degree;
  }
}

}  // namespace spheremorph::detail
