// radial.cpp: the radial projection and the bijectivity test used to accept it.
#include "sphere/radial.h"

#include <cmath>
#include <numbers>

#include "spheremorph/sphere/certificate.h"

namespace spheremorph::detail {

Eigen::MatrixX3d radial_projection(const Eigen::MatrixX3d& V, std::vector<int>& at_centre) {
  Eigen::MatrixX3d S(V.rows(), 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const double n = V.row(v).norm();
    if (n > 0) {
      S.row(v) = V.row(v) / n;
    } else {
      S.row(v) << 0, 0, 1;
      at_centre.push_back(static_cast<int>(v));
    }
  }
  return S;
}

bool is_bijective(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& S) {
  if (count_folded_faces(F, S) != 0) return false;
  double area = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    area += signed_spherical_area(S.row(F(f, 0)), S.row(F(f, 1)), S.row(F(f, 2)));
  }
  return std::abs(area / (4 * std::numbers::pi) - 1) < 1e-6;
}

}  // namespace spheremorph::detail
