// nearest.cpp: NearestRows over nanoflann's k-d tree (nearest.h).
#include "core/nearest.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <nanoflann.hpp>
#include <vector>

namespace spheremorph::detail {

struct NearestRows::Tree {
  using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;
  using Index = nanoflann::KDTreeEigenMatrixAdaptor<Points, 3, nanoflann::metric_L2_Simple>;
  // The adaptor builds the tree as it is constructed (after `points`, declared first).
  explicit Tree(const Eigen::MatrixX3d& P) : points(P), index(3, std::cref(points), 16) {}
  Points points;
  Index index;
};

NearestRows::NearestRows(const Eigen::MatrixX3d& P) : tree_(std::make_unique<Tree>(P)) {}
NearestRows::~NearestRows() = default;

Eigen::Index NearestRows::nearest(const Eigen::RowVector3d& p, double* squared_distance) const {
  const double query[3] = {p(0), p(1), p(2)};
  Eigen::Index row = 0;
  double d2 = 0;
  tree_->index.query(query, 1, &row, &d2);
  if (squared_distance != nullptr) *squared_distance = d2;
  return row;
}

double mean_nearest_distance(const Eigen::MatrixX3d& P, const NearestRows& Q, Eigen::Index max_rows,
                             double trim) {
  const std::vector<Eigen::Index> rows = sample_rows(P.rows(), static_cast<int>(max_rows));
  std::vector<double> d;
  d.reserve(rows.size());
  for (const Eigen::Index i : rows) {
    double d2 = 0;
    Q.nearest(P.row(i), &d2);
    d.push_back(std::sqrt(d2));
  }
  if (trim > 0) {
    std::sort(d.begin(), d.end());
    d.resize(d.size() - static_cast<std::size_t>(static_cast<double>(d.size()) * trim));
  }
  double sum = 0;
  for (const double x : d) sum += x;
  return sum / static_cast<double>(std::max<std::size_t>(d.size(), 1));
}

double mean_nearest_distance(const Eigen::MatrixX3d& P, const Eigen::MatrixX3d& Q,
                             Eigen::Index max_rows, double trim) {
  return mean_nearest_distance(P, NearestRows(Q), max_rows, trim);
}

}  // namespace spheremorph::detail
