// init_progressive.cpp: our coarse-to-fine initial map, `progressive` (after Praun and Hoppe,
// "Spherical parametrization and remeshing", SIGGRAPH 2003, written here from the idea).
//
// The mesh is simplified by half-edge collapses down to a tetrahedron, which is placed on the
// sphere as a regular one (the orientation-preserving assignment closest to the vertices'
// directions). The collapses are then undone in reverse order; each restored vertex u starts an
// infinitesimal step from the vertex v it was merged into, inside the wedge between its two new
// faces, where every face around u is positive (near v each of u's faces behaves like the
// corresponding face of v, which is positive, and the two new faces are positive by the choice of
// the wedge); the exact predicate confirms it, halving the step until it does. Then u and its
// neighbours move towards their own directions (the paper objective's targets) as far as their
// faces allow. Every map along the way covers the sphere once, so the result is fold-free by
// construction, and it stays close to the radial directions, so the optimisation starts near its
// optimum and nothing is crowded the way a harmonic embedding crowds long limbs.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <vector>

#include "core/points.h"
#include "sphere/optimise_common.h"
#include "sphere/radial.h"
#include "sphere/sphere_rings.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/core/predicates.h"
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/sphere_init.h"

namespace spheremorph {
namespace {

using Face = std::array<int, 3>;

struct Collapse {
  int removed = -1, kept = -1;
  std::vector<int> faces;    ///< the faces around `removed` before the collapse
  std::vector<Face> before;  ///< their corners before the collapse
};

void erase_value(std::vector<int>& list, int value) {
  const auto it = std::find(list.begin(), list.end(), value);
  if (it != list.end()) {
    *it = list.back();
    list.pop_back();
  }
}

bool contains(const Face& f, int v) { return f[0] == v || f[1] == v || f[2] == v; }

/// The face rotated to start at v, as the pair that follows v.
std::array<int, 2> pair_after(const Face& f, int v) {
  const int k = f[0] == v ? 0 : f[1] == v ? 1 : 2;
  return {f[(k + 1) % 3], f[(k + 2) % 3]};
}

struct Hierarchy {
  std::vector<Face> faces;
  std::vector<unsigned char> face_alive, vertex_alive;
  std::vector<std::vector<int>> around;  ///< alive faces around each vertex
  std::vector<int> mark;
  int stamp = 0;

  /// The faces around v as pairs (a, b) of faces (v, a, b), into `out`.
  void pairs(int v, std::vector<std::array<int, 2>>& out) const {
    out.clear();
    for (int f : around[static_cast<std::size_t>(v)]) {
      out.push_back(pair_after(faces[static_cast<std::size_t>(f)], v));
    }
  }

  /// Neighbours of v, each once, into `out`.
  void neighbours(int v, std::vector<int>& out) {
    ++stamp;
    out.clear();
    for (int f : around[static_cast<std::size_t>(v)]) {
      for (int x : faces[static_cast<std::size_t>(f)]) {
        if (x != v && mark[static_cast<std::size_t>(x)] != stamp) {
          mark[static_cast<std::size_t>(x)] = stamp;
          out.push_back(x);
        }
      }
    }
  }
  std::vector<int> scratch;

  /// Collapses u into v if the link condition holds (the result is again a simplicial sphere).
  bool collapse(int u, int v, Collapse& record) {
    const auto& fu = around[static_cast<std::size_t>(u)];
    std::vector<int> shared;
    for (int f : fu) {
      if (contains(faces[static_cast<std::size_t>(f)], v)) shared.push_back(f);
    }
    if (shared.size() != 2) return false;
    neighbours(u, scratch);  // marks u's neighbours with the current stamp
    const int u_stamp = stamp;
    int common = 0;
    for (int f : around[static_cast<std::size_t>(v)]) {
      for (int x : faces[static_cast<std::size_t>(f)]) {
        if (x != u && x != v && mark[static_cast<std::size_t>(x)] == u_stamp) {
          mark[static_cast<std::size_t>(x)] = -1;  // count once
          ++common;
        }
      }
    }
    if (common != 2) return false;
    record.removed = u;
    record.kept = v;
    record.faces = fu;
    record.before.clear();
    for (int f : fu) record.before.push_back(faces[static_cast<std::size_t>(f)]);
    for (int f : shared) {
      face_alive[static_cast<std::size_t>(f)] = 0;
      for (int x : faces[static_cast<std::size_t>(f)]) {
        if (x != u) erase_value(around[static_cast<std::size_t>(x)], f);
      }
    }
    for (int f : record.faces) {
      if (!face_alive[static_cast<std::size_t>(f)]) continue;
      for (int& x : faces[static_cast<std::size_t>(f)]) {
        if (x == u) x = v;
      }
      around[static_cast<std::size_t>(v)].push_back(f);
    }
    around[static_cast<std::size_t>(u)].clear();
    vertex_alive[static_cast<std::size_t>(u)] = 0;
    return true;
  }

  /// Undoes a collapse (the faces get their old corners back).
  void restore(const Collapse& c) {
    const int u = c.removed, v = c.kept;
    for (std::size_t k = 0; k < c.faces.size(); ++k) {
      const int f = c.faces[k];
      if (face_alive[static_cast<std::size_t>(f)]) {
        erase_value(around[static_cast<std::size_t>(v)], f);  // it was v's only by the collapse
      } else {
        face_alive[static_cast<std::size_t>(f)] = 1;
        for (int x : c.before[k]) {
          if (x != u) around[static_cast<std::size_t>(x)].push_back(f);
        }
      }
      faces[static_cast<std::size_t>(f)] = c.before[k];
    }
    around[static_cast<std::size_t>(u)] = c.faces;
    vertex_alive[static_cast<std::size_t>(u)] = 1;
  }
};

/// The mesh refined so far and its map, for ProgressiveInitOptions::at_level; `ids` receives the
/// original id of each of its vertices.
Mesh partial_mesh(const Hierarchy& h, const Mesh& centred, const Eigen::MatrixX3d& S,
                  std::vector<int>& ids, Eigen::MatrixX3d& partial_S) {
  std::vector<int> index(h.vertex_alive.size(), -1);
  ids.clear();
  for (std::size_t v = 0; v < h.vertex_alive.size(); ++v) {
    if (!h.vertex_alive[v]) continue;
    index[v] = static_cast<int>(ids.size());
    ids.push_back(static_cast<int>(v));
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(ids.size()), 3);
  partial_S.resize(m.V.rows(), 3);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    m.V.row(static_cast<Eigen::Index>(k)) = centred.V.row(ids[k]);
    partial_S.row(static_cast<Eigen::Index>(k)) = S.row(ids[k]);
  }
  std::vector<Face> faces;
  for (std::size_t f = 0; f < h.faces.size(); ++f) {
    if (h.face_alive[f]) faces.push_back(h.faces[f]);
  }
  m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k)
      m.F(static_cast<Eigen::Index>(f), k) = index[static_cast<std::size_t>(faces[f][k])];
  }
  return m;
}

bool all_positive(const Eigen::Vector3d& p, const std::vector<std::array<int, 2>>& pairs,
                  const Eigen::MatrixX3d& S) {
  for (const auto& [a, b] : pairs) {
    if (orient_sphere(detail::point_of(p), detail::point_of(S, a), detail::point_of(S, b)) <= 0) {
      return false;
    }
  }
  return true;
}

}  // namespace

InitResult progressive_init(const Mesh& centred, const ProgressiveInitOptions& options) {
  const int n = static_cast<int>(centred.V.rows());
  {
    // The radial projection, when it is a bijection, is the optimum itself.
    std::vector<int> at_centre;
    Eigen::MatrixX3d radial = detail::radial_projection(centred.V, at_centre);
    if (at_centre.empty() && detail::is_bijective(centred.F, radial)) {
      InitResult r;
      r.S = std::move(radial);
      r.detail = "radial projection (already a bijection)";
      return r;
    }
  }
  const int face_count = static_cast<int>(centred.F.rows());
  Hierarchy h;
  h.faces.resize(static_cast<std::size_t>(face_count));
  h.face_alive.assign(static_cast<std::size_t>(face_count), 1);
  h.vertex_alive.assign(static_cast<std::size_t>(n), 1);
  h.around.resize(static_cast<std::size_t>(n));
  h.mark.assign(static_cast<std::size_t>(n), 0);
  for (int f = 0; f < face_count; ++f) {
    h.faces[static_cast<std::size_t>(f)] = {centred.F(f, 0), centred.F(f, 1), centred.F(f, 2)};
    for (int k = 0; k < 3; ++k) h.around[static_cast<std::size_t>(centred.F(f, k))].push_back(f);
  }
  Eigen::MatrixX3d targets(n, 3);
  for (int v = 0; v < n; ++v) {
    const double r = centred.V.row(v).norm();
    targets.row(v) = r > 0 ? Eigen::RowVector3d(centred.V.row(v) / r) : Eigen::RowVector3d(0, 0, 1);
  }

  // Simplify: shortest edges first (lazy priority queue), removing the endpoint of lower degree.
  using Entry = std::pair<double, std::array<int, 2>>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  const auto push = [&](int a, int b) {
    queue.push(
        {(centred.V.row(a) - centred.V.row(b)).squaredNorm(), {std::min(a, b), std::max(a, b)}});
  };
  for (int f = 0; f < face_count; ++f) {
    for (int k = 0; k < 3; ++k) {
      if (centred.F(f, k) < centred.F(f, (k + 1) % 3))
        push(centred.F(f, k), centred.F(f, (k + 1) % 3));
    }
  }
  std::vector<int> ring;
  std::vector<std::array<int, 2>> pairs_u, pairs_x;
  std::vector<Collapse> collapses;
  collapses.reserve(static_cast<std::size_t>(std::max(n - 4, 0)));
  int alive = n;
  bool rescanned = false;
  while (alive > 4) {
    if (queue.empty()) {
      if (rescanned) {
        throw Error(ErrorCode::MapFailed, "progressive: the simplification stopped at " +
                                              std::to_string(alive) + " vertices");
      }
      rescanned = true;
      for (int f = 0; f < face_count; ++f) {
        if (!h.face_alive[static_cast<std::size_t>(f)]) continue;
        const Face& t = h.faces[static_cast<std::size_t>(f)];
        for (int k = 0; k < 3; ++k) push(t[k], t[(k + 1) % 3]);
      }
      continue;
    }
    const auto [a, b] = queue.top().second;
    queue.pop();
    if (!h.vertex_alive[static_cast<std::size_t>(a)] ||
        !h.vertex_alive[static_cast<std::size_t>(b)])
      continue;
    const bool a_smaller = h.around[static_cast<std::size_t>(a)].size() <=
                           h.around[static_cast<std::size_t>(b)].size();
    const int u = a_smaller ? a : b, v = a_smaller ? b : a;
    Collapse record;
    if (!h.collapse(u, v, record)) continue;
    collapses.push_back(std::move(record));
    --alive;
    rescanned = false;
    // All of v's edges again, not only those it inherits from u: an edge that failed the link
    // condition may pass now, and it must come back in length order.
    h.neighbours(v, ring);
    for (int x : ring) push(v, x);
    if (options.progress && alive % 65536 == 0) {
      options.progress("init", 0.5 * (n - alive) / n,
                       "simplified to " + std::to_string(alive) + " vertices");
    }
  }

  // The base tetrahedron on a regular one, turned: for each orientation-preserving assignment of
  // its corners, the rotation that brings them closest to the four vertices' own directions
  // (Kabsch); the assignment closest after its rotation wins. Fixed corners would make the map
  // depend on how the mesh is turned in its file: with them the maps of a mesh and of a turned
  // copy differed by more than the turn.
  std::vector<int> base;
  for (int v = 0; v < n; ++v) {
    if (h.vertex_alive[static_cast<std::size_t>(v)]) base.push_back(v);
  }
  int base_face = -1;
  for (int f = 0; f < face_count && base_face < 0; ++f) {
    if (h.face_alive[static_cast<std::size_t>(f)]) base_face = f;
  }
  const double s = 1 / std::sqrt(3.0);
  const std::array<Eigen::Vector3d, 4> corners{Eigen::Vector3d(s, s, s), Eigen::Vector3d(s, -s, -s),
                                               Eigen::Vector3d(-s, s, -s),
                                               Eigen::Vector3d(-s, -s, s)};
  Eigen::MatrixX3d S = Eigen::MatrixX3d::Zero(n, 3);
  Eigen::MatrixX3d base_targets(4, 3), placed(4, 3), best(4, 3);
  for (int k = 0; k < 4; ++k) base_targets.row(k) = targets.row(base[static_cast<std::size_t>(k)]);
  std::array<int, 4> perm{0, 1, 2, 3};
  double best_score = -1e300;
  do {
    for (int k = 0; k < 4; ++k)
      S.row(base[static_cast<std::size_t>(k)]) =
          corners[static_cast<std::size_t>(perm[static_cast<std::size_t>(k)])].transpose();
    const Face& t = h.faces[static_cast<std::size_t>(base_face)];
    if (orient_sphere(detail::point_of(S, t[0]), detail::point_of(S, t[1]),
                      detail::point_of(S, t[2])) <= 0) {
      continue;
    }
    for (int k = 0; k < 4; ++k) placed.row(k) = S.row(base[static_cast<std::size_t>(k)]);
    placed = (placed * detail::best_rotation(placed, base_targets).transpose()).eval();
    placed.rowwise().normalize();
    const double score = (placed.array() * base_targets.array()).sum();
    if (score > best_score) {
      best_score = score;
      best = placed;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  for (int k = 0; k < 4; ++k) S.row(base[static_cast<std::size_t>(k)]) = best.row(k);
  {
    const Face& t = h.faces[static_cast<std::size_t>(base_face)];
    if (orient_sphere(detail::point_of(S, t[0]), detail::point_of(S, t[1]),
                      detail::point_of(S, t[2])) <= 0)
      throw Error(ErrorCode::MapFailed, "progressive: the turned base tetrahedron is folded");
  }

  // Refine: undo the collapses, newest first.
  int faces_alive = 4;
  std::size_t next_level = 0;
  std::vector<int> partial_ids;
  Eigen::MatrixX3d partial_S;
  for (std::size_t i = collapses.size(); i-- > 0;) {
    const Collapse& c = collapses[i];
    h.restore(c);
    faces_alive += 2;
    const int u = c.removed, v = c.kept;
    h.pairs(u, pairs_u);
    // The two new faces: (u, v, w1) and (v, u, w2).
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    const Eigen::Vector3d pv = S.row(v).transpose();
    double shortest = 2;
    for (const auto& [a, b] : pairs_u) {
      if (a == v) d += pv.cross(S.row(b).transpose()).normalized();  // face (u, v, b)
      if (b == v) d += S.row(a).transpose().cross(pv).normalized();  // face (u, a, v)
      if (a != v) shortest = std::min(shortest, (S.row(a).transpose() - pv).norm());
    }
    d -= d.dot(pv) * pv;
    if (!(d.norm() > 0)) d = pv.unitOrthogonal();
    d.normalize();
    bool placed = false;
    for (double step = 0.5 * shortest; step > 0 && !placed; step *= 0.5) {
      const Eigen::Vector3d p = (pv + step * d).normalized();
      if (p != pv && all_positive(p, pairs_u, S)) {
        S.row(u) = p.transpose();
        placed = true;
      }
    }
    if (!placed) {
      throw Error(ErrorCode::MapFailed, "progressive: no position for vertex " + std::to_string(u) +
                                            " next to vertex " + std::to_string(v) +
                                            " keeps its faces positive");
    }
    const double floor = detail::orientation_floor(1e-3, faces_alive);
    // Each of u and its neighbours moves first towards the middle of its ring (u's new faces,
    // and the faces it cut out of v's, start thin; without this thin faces beget thinner ones),
    // then towards its own direction.
    const auto relax = [&](int x, const std::vector<std::array<int, 2>>& pairs_x) {
      Eigen::Vector3d middle = Eigen::Vector3d::Zero();
      for (const auto& pair : pairs_x) middle += S.row(pair[0]).transpose();
      if (middle.norm() > 0) {
        detail::move_towards(x, middle.normalized(), S, pairs_x.data(), pairs_x.size(), floor,
                             nullptr, 1.0);
      }
      if (options.towards_directions)
        detail::move_towards(x, targets.row(x).transpose(), S, pairs_x.data(), pairs_x.size(),
                             floor, nullptr, 1.0);
    };
    relax(u, pairs_u);
    h.neighbours(u, ring);
    for (int x : ring) {
      h.pairs(x, pairs_x);
      relax(x, pairs_x);
    }
    if (options.towards_directions)
      detail::move_towards(u, targets.row(u).transpose(), S, pairs_u.data(), pairs_u.size(), floor,
                           nullptr, 1.0);
    const int restored = n - static_cast<int>(i);
    while (next_level < options.levels.size() && options.levels[next_level] < restored)
      ++next_level;
    if (options.at_level && next_level < options.levels.size() &&
        options.levels[next_level] == restored) {
      ++next_level;
      const Mesh partial = partial_mesh(h, centred, S, partial_ids, partial_S);
      options.at_level(partial, partial_ids, partial_S);
      if (partial_S.rows() != partial.V.rows() || count_folded_faces(partial.F, partial_S) > 0)
        throw Error(ErrorCode::MapFailed, "progressive: the map at level " +
                                              std::to_string(restored) +
                                              " vertices came back folded or resized");
      for (std::size_t k = 0; k < partial_ids.size(); ++k)
        S.row(partial_ids[k]) = partial_S.row(static_cast<Eigen::Index>(k));
    }
    if (options.progress && i % 65536 == 0) {
      options.progress("init", 0.5 + 0.5 * (collapses.size() - i) / collapses.size(),
                       "refined to " + std::to_string(n - static_cast<int>(i)) + " vertices");
    }
  }
  InitResult result;
  result.S = std::move(S);
  result.iterations = static_cast<int>(collapses.size());
  result.detail = "progressive: " + std::to_string(collapses.size()) +
                  " edge collapses to a tetrahedron, undone one by one on the sphere";
  return result;
}

}  // namespace spheremorph
