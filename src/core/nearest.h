// nearest.h: the nearest row of a point set, by a k-d tree (nanoflann) built once and queried
// many times; for the feature stage's pairings, registrations and fits, which compare thousands
// of points against a whole mesh (a brute-force search cost samples × #V per query round: at a
// million vertices, hours), and for the sphere map's coarse levels, which carry each target to
// the level's vertex nearest it.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <vector>

namespace spheremorph::detail {

/// `count` of n rows, evenly spread by index.
inline std::vector<Eigen::Index> sample_rows(Eigen::Index n, int count) {
  std::vector<Eigen::Index> rows;
  const Eigen::Index k = std::min<Eigen::Index>(n, count);
  for (Eigen::Index i = 0; i < k; ++i) rows.push_back(i * n / k);
  return rows;
}

class NearestRows {
 public:
  /// Indexes the rows of P (copied: the index does not depend on P's lifetime).
  /// \pre P has at least one row and finite entries.
  explicit NearestRows(const Eigen::MatrixX3d& P);
  ~NearestRows();
  NearestRows(const NearestRows&) = delete;
  NearestRows& operator=(const NearestRows&) = delete;

  /// The row of P nearest to p (between rows at exactly the same distance, the tree's choice,
  /// the same on every run), and its squared distance when `squared_distance` is not null.
  /// Thread-safe: queries do not change the index.
  Eigen::Index nearest(const Eigen::RowVector3d& p, double* squared_distance = nullptr) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

/// The mean, over up to `max_rows` rows of P (evenly spread by index), of the distance to the
/// nearest row of Q; with `trim` > 0 the largest `trim` fraction of those distances is left out.
double mean_nearest_distance(const Eigen::MatrixX3d& P, const NearestRows& Q, Eigen::Index max_rows,
                             double trim = 0);
/// The same, indexing Q first.
double mean_nearest_distance(const Eigen::MatrixX3d& P, const Eigen::MatrixX3d& Q,
                             Eigen::Index max_rows, double trim = 0);

}  // namespace spheremorph::detail
