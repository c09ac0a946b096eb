#include "spheremorph/core/mesh.h"

#include "spheremorph/core/errors.h"

namespace spheremorph {

Mesh to_mesh(const PolygonSoup& triangles) {
  Mesh m;
  const std::int64_t nv = triangles.vertex_count();
  const std::int64_t nf = triangles.face_count();
  m.V.resize(nv, 3);
  for (std::int64_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) m.V(v, k) = triangles.positions[v][k];
  }
  m.F.resize(nf, 3);
  for (std::int64_t f = 0; f < nf; ++f) {
    if (triangles.face_size(f) != 3) {
      throw Error(ErrorCode::Internal, "to_mesh: face " + std::to_string(f) + " has " +
                                           std::to_string(triangles.face_size(f)) + " corners");
    }
    const std::int32_t* c = triangles.face_begin(f);
    for (int k = 0; k < 3; ++k) m.F(f, k) = c[k];
  }
  return m;
}

PolygonSoup to_soup(const Mesh& mesh, const std::string& name) {
  PolygonSoup s;
  s.name = name;
  s.positions.resize(mesh.V.rows());
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    s.positions[v] = {mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)};
  }
  s.indices.reserve(mesh.F.rows() * 3);
  s.offsets.reserve(mesh.F.rows() + 1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const std::int32_t c[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    s.add_face(c, 3);
  }
  return s;
}

}  // namespace spheremorph
