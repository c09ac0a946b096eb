// render.h: pictures of meshes and morphs, off-screen.
//
// A RenderScene is one set of triangles with one or more key shapes (rows of positions); t in
// [0, 1] walks through them in order (two shapes: the paper's P(t) = (1 − t) PA + t PB; K + 1
// shapes: segment k of K blends shape k into shape k + 1). The blend runs on the GPU, in a GLSL
// vertex shader, as the paper's interpolation does (§4), through OpenGL ES 3 on an EGL context
// without any window: the GPU when there is one, Mesa's software rasteriser (llvmpipe) on a
// headless server. Images are 8-bit RGB, rows top to bottom.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "spheremorph/core/names.h"

namespace spheremorph {

/// Where the camera looks from: front (+z towards the viewer, y up), side (from +x), top (from
/// +y, looking down, −z up in the picture) and iso (from (1, 0.8, 1.4), y up).
enum class View { Front, Side, Top, Iso };
inline constexpr auto kViewNames = make_name_table<View>({
    {View::Front, "front"},
    {View::Side, "side"},
    {View::Top, "top"},
    {View::Iso, "iso"},
});
inline const char* view_name(View view) { return kViewNames.name(view); }

struct RenderScene {
  Eigen::MatrixX3i F;                    ///< counter-clockwise seen from outside
  std::vector<Eigen::MatrixX3d> shapes;  ///< key shapes, each with a row per vertex (>= 1)
  /// Per-vertex colours in [0, 1] (a row per vertex), or empty: then the surface is `colour_a`
  /// at t = 0 turning into `colour_b` at t = 1 (one colour for A's side, one for B's).
  Eigen::MatrixX3f colours;
  /// Shade as a sphere around the origin: each vertex's normal is its own direction (a sphere
  /// map's crowded faces would otherwise shade by their rounding).
  bool radial_normals = false;
};

struct RenderOptions {
  int width = 512, height = 512;  ///< pixels, 1 to 8192 each
  View view = View::Iso;
  bool wire = false;  ///< draw the edges of the triangles over the surface
  bool flat = false;  ///< one normal per face (facets) instead of smooth vertex normals
  int samples = 4;    ///< multisampling (clamped to what the context offers)
  Eigen::Vector3f background{1.0f, 1.0f, 1.0f};
  Eigen::Vector3f colour_a{0.93f, 0.55f, 0.32f};  ///< A's side: a warm orange
  Eigen::Vector3f colour_b{0.30f, 0.55f, 0.85f};  ///< B's side: a cool blue
  Eigen::Vector3f outline{0.12f, 0.12f, 0.14f};   ///< the silhouette's outline
  float outline_pixels = 1.5f;                    ///< its width (0: none)
  /// The key shapes stay on the GPU together while they take at most this many bytes (72 a face
  /// each); beyond it only the two a frame blends are kept, uploaded when a frame needs them
  /// (the same pictures, with uploads between frames of different segments).
  std::size_t resident_shape_bytes = std::size_t{1} << 30;
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width × height × 3, rows top to bottom
};

/// An off-screen renderer of one scene: the EGL context, the shaders and the buffers are made
/// once, so that many frames of the same scene cost only their drawing. Not copyable; several
/// may live in one thread (each makes its own context current when it draws), and one is used
/// by one thread at a time.
class Renderer {
 public:
  /// \throw Error(InvalidArgument) for a scene without shapes, shapes of different rows, a face
  ///        index out of range, a non-finite position, colours of the wrong rows, or a size out
  ///        of range.
  /// \throw Error(RenderFailed) when no EGL display or OpenGL ES 3 context can be made (the
  ///        message says which call failed).
  Renderer(const RenderScene& scene, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The picture at t in [0, 1] (the camera frames every key shape, so frames line up).
  /// \throw Error(InvalidArgument) for t outside [0, 1] or NaN; Error(RenderFailed) when its
  ///        context cannot be made current again.
  Image render(double t);
  /// The key shapes uploaded to the GPU so far: each once when they all fit in
  /// RenderOptions::resident_shape_bytes, else as frames of other segments need them. Never
  /// throws.
  std::size_t uploads() const;
  /// What draws: the GL_RENDERER string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string device() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// The frames at `times` of one scene (one Renderer).
std::vector<Image> render_frames(const RenderScene& scene, const RenderOptions& options,
                                 const std::vector<double>& times);

/// `panels` side by side, left to right, all of the same size.
/// \throw Error(InvalidArgument) when empty or of different sizes.
Image side_by_side(const std::vector<Image>& panels);

/// The number of pixels that differ from `background` (by more than `tolerance` in a channel).
std::int64_t count_foreground(const Image& image, const Eigen::Vector3f& background,
                              int tolerance = 8);

}  // namespace spheremorph
