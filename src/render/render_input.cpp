// render_input.cpp: see render_input.h.
#include "spheremorph/render/render_input.h"

#include <string>

#include "spheremorph/core/errors.h"
#include "spheremorph/features/features.h"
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

/// The region colours of features.h, as floats.
Eigen::MatrixX3f colours_of_regions(const std::vector<std::int32_t>& region) {
  Eigen::VectorXi r(static_cast<Eigen::Index>(region.size()));
  for (std::size_t v = 0; v < region.size(); ++v) r[static_cast<Eigen::Index>(v)] = region[v];
  return region_colours(r).cast<float>() / 255.0f;
}

RenderInput morph_input(const std::string& path, MorphGlbContents glb,
                        const RenderInputOptions& options) {
  if (!options.colours_from.empty())
    throw Error(ErrorCode::InvalidArgument,
                path + ": a morph .glb has its own colours (--colours-from is for a mesh)");
  RenderInput in;
  in.scene.F = std::move(glb.F);
  if (options.regions) {
    if (glb.region_a.empty())
      throw Error(ErrorCode::InvalidArgument,
                  path +
                      ": the morph holds no feature regions (_REGION_A): morph with --features "
                      "paper or auto");
    in.scene.colours = colours_of_regions(glb.region_a);
  }
  if (options.sphere) {
    if (glb.sphere.rows() == 0)
      throw Error(ErrorCode::InvalidArgument,
                  path +
                      ": the morph holds no positions on the sphere (_SPHERE): morph without "
                      "--plain");
    if (!options.regions) in.scene.colours = position_colours(glb.base);
    in.scene.shapes = {std::move(glb.sphere)};
    in.scene.radial_normals = true;
    return in;
  }
  // Every target in order (an arap morph carries its in-between shapes at t = k / K, evenly
  // spaced, which is how the renderer spreads t over them).
  in.morph = true;
  in.scene.shapes = {std::move(glb.base)};
  for (Eigen::MatrixX3d& shape : glb.targets) in.scene.shapes.push_back(std::move(shape));
  return in;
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

RenderInput read_render_input(const std::string& path, const RenderInputOptions& options) {
  RenderInput in;
  const std::string& colours_from = options.colours_from;
  if (is_gltf(path)) {
    try {
      MorphGlbContents glb = read_morph_glb(path);
      return morph_input(path, std::move(glb), options);
    } catch (const Error& e) {
      if (e.code() != ErrorCode::BadHeader) throw;  // not a morph: read it as a mesh below
    }
  }
  if (options.sphere || options.regions)
    throw Error(ErrorCode::InvalidArgument,
                path + ": not a morph .glb, so it has no " +
                    (options.sphere ? "merged mesh on the sphere" : "feature regions") +
                    " to draw (for a mesh's regions, render the mesh with --regions)");
  const ReadOptions& read = options.read;
  const PolygonSoup soup = read_soup(path, read);
  in.scene.F = fans_of(soup);
  in.scene.shapes = {positions_of(soup)};
  // A sphere map (every vertex on the unit sphere, as `map` writes them) shades as the sphere.
  in.scene.radial_normals =
      soup.vertex_count() > 0 &&
      ((in.scene.shapes.front().rowwise().norm().array() - 1.0).abs() < 1e-9).all();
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
