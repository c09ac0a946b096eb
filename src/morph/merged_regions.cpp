// merged_regions.cpp: the feature region of each merged vertex, taken from its source mesh, so
// that the morph GLB can colour the regions of A and of B on the one merged mesh.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "spheremorph/core/errors.h"
#include "spheremorph/morph/morph_export.h"

namespace spheremorph {

std::vector<std::int32_t> merged_vertex_regions(const std::vector<std::int32_t>& face,
                                                const Eigen::MatrixX3d& bary,
                                                const Eigen::MatrixX3i& F,
                                                const Eigen::VectorXi& region) {
  if (bary.rows() != static_cast<Eigen::Index>(face.size())) {
    throw Error(ErrorCode::InvalidArgument, "merged regions: " + std::to_string(face.size()) +
                                                " faces but " + std::to_string(bary.rows()) +
                                                " barycentric rows");
  }
  std::vector<std::int32_t> out(face.size());
  for (std::size_t v = 0; v < face.size(); ++v) {
    const std::int32_t f = face[v];
    if (f < 0 || f >= F.rows()) {
      throw Error(ErrorCode::InvalidArgument, "merged regions: vertex " + std::to_string(v) +
                                                  " lies in face " + std::to_string(f) + " of " +
                                                  std::to_string(F.rows()));
    }
    // The largest coordinate names the nearest corner; a vertex of the mesh has 1 there.
    Eigen::Index k = 0;
    bary.row(static_cast<Eigen::Index>(v)).maxCoeff(&k);
    const int corner = F(f, k);
    if (corner < 0 || corner >= region.size()) {
      throw Error(ErrorCode::InvalidArgument, "merged regions: corner " + std::to_string(corner) +
                                                  " has no region (" +
                                                  std::to_string(region.size()) + " given)");
    }
    out[v] = region(corner);
  }
  return out;
}

}  // namespace spheremorph
