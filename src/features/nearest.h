// nearest.h: the nearest row of a point set, by a k-d tree (nanoflann) built once and queried
// many times; for the feature stage's pairings, registrations and fits, which compare thousands
// of points against a whole mesh (a brute-force search cost samples × #V per query round: at a
// million vertices, hours).
#pragma once

#include <Eigen/Core>
#include <memory>

namespace spheremorph::detail {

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
