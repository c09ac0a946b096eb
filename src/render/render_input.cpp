// render_input.cpp: see render_input.h.
#include "spheremorph/render/render_input.h"

#include <string>

#include "spheremorph/core/errors.h"
#include "spheremorph/io/io.h"
#include "spheremorph/morph/morph_export.h"

namespace spheremorph {
namespace {

Eigen::MatrixX3d positions_of(const PolygonSoup& soup) {
  Eigen::MatrixX3d V(soup.vertex_count(), 3);
  for (std::int64_t v = 0; v < soup.vertex_count(); ++v)
    for (int c = 0; c < 3; ++c)
      V(v, c) = soup.positions[static_cast<std::size_t>(v)][static_cast<std::size_t>(c)];
  return V;
}

/// Every polygon of the soup as a fan of triangles from its first corner.
Eigen::MatrixX3i fans_of(const PolygonSoup& soup) {
  std::int64_t triangles = 0;
  for (std::int64_t f = 0; f < soup.face_count(); ++f)
    triangles += std::max<std::int64_t>(0, soup.face_size(f) - 2);
  Eigen::MatrixX3i F(triangles, 3);
  Eigen::Index row = 0;
  for (std::int64_t f = 0; f < soup.face_count(); ++f) {
    const std::int32_t* c = soup.face_begin(f);
    for (std::int64_t k = 1; k + 1 < soup.face_size(f); ++k) F.row(row++) << c[0], c[k], c[k + 1];
  }
  return F;
}

bool is_gltf(const std::string& path) {
  const Format f = format_from_extension(path);
  return f == Format::Glb || f == Format::Gltf;
}

}  // namespace

Eigen::MatrixX3f position_colours(const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3f C(V.rows(), 3);
  if (V.rows() == 0) return C;
  const Eigen::RowVector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  const Eigen::RowVector3d span = (hi - lo).cwiseMax(1e-300);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    for (int c = 0; c < 3; ++c)
      C(v, c) = static_cast<float>(0.2 + 0.7 * (V(v, c) - lo(c)) / span(c));
  return C;
}

RenderInput read_render_input(const std::string& path, const std::string& colours_from,
                              const ReadOptions& read) {
  RenderInput in;
  if (is_gltf(path) && colours_from.empty()) {
    try {
      MorphGlbContents glb = read_morph_glb(path);
      in.morph = true;
      in.scene.F = std::move(glb.F);
      in.scene.shapes = {std::move(glb.base), std::move(glb.target)};
      return in;
    } catch (const Error& e) {
      if (e.code() != ErrorCode::BadHeader) throw;  // not a morph: read it as a mesh below
    }
  }
  const PolygonSoup soup = read_soup(path, read);
  in.scene.F = fans_of(soup);
  in.scene.shapes = {positions_of(soup)};
  if (colours_from.empty()) {
    in.scene.colours = position_colours(in.scene.shapes.front());
  } else {
    const PolygonSoup source = read_soup(colours_from, read);
    if (source.vertex_count() != soup.vertex_count())
      throw Error(
          ErrorCode::InvalidArgument,
          colours_from + " has " + std::to_string(source.vertex_count()) + " vertices and " + path +
              " " + std::to_string(soup.vertex_count()) +
              ": colours come vertex by vertex, so both need the same vertices (a mesh and its "
              "sphere map)");
    in.scene.colours = position_colours(positions_of(source));
  }
  return in;
}

}  // namespace spheremorph
