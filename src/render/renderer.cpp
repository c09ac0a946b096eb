// renderer.cpp: the Renderer of render.h.
//
// Each key shape goes to the GPU unindexed (three corners per triangle: the wireframe needs a
// barycentric coordinate per corner), as position and unit vertex normal. A frame at t picks the
// segment k of the K = #shapes − 1 segments and its blend s, binds shapes k and k + 1 to the
// vertex shader's two inputs and draws into a multisampled framebuffer; the multisampled picture
// is resolved into a texture, and the outline pass composites it over the background into the
// picture that is read back. Shapes go to the GPU when a frame first needs them: all of them stay
// there when they fit in RenderOptions::resident_shape_bytes (1 GiB), otherwise only the two a
// frame draws (an unindexed shape takes 72 bytes a face: 2 GB for each of the 9 shapes of a
// 28M-face morph, which no longer fit in the memory of the machine that made the morph).
#include <GLES3/gl3.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/vertex_normals.h"
#include "render/camera.h"
#include "render/egl_context.h"
#include "render/shaders.h"
#include "spheremorph/core/errors.h"
#include "spheremorph/render/render.h"

namespace spheremorph {
namespace {

constexpr int kMaxSize = 8192;
constexpr std::size_t kNoShape = static_cast<std::size_t>(-1);

void check_scene(const RenderScene& scene, const RenderOptions& options) {
  if (scene.shapes.empty())
    throw Error(ErrorCode::InvalidArgument, "render: a scene without shapes");
  const Eigen::Index n = scene.shapes.front().rows();
  for (std::size_t k = 0; k < scene.shapes.size(); ++k) {
    const Eigen::MatrixX3d& S = scene.shapes[k];
    if (S.rows() != n)
      throw Error(ErrorCode::InvalidArgument, "render: shape " + std::to_string(k) + " has " +
                                                  std::to_string(S.rows()) + " vertices, shape 0 " +
                                                  std::to_string(n));
    if (!S.allFinite())
      throw Error(ErrorCode::InvalidArgument,
                  "render: shape " + std::to_string(k) + " has a position that is not finite");
  }
  if (scene.F.size() > 0 && (scene.F.minCoeff() < 0 || scene.F.maxCoeff() >= n))
    throw Error(ErrorCode::InvalidArgument,
                "render: a face index is not a vertex (" + std::to_string(n) + " vertices)");
  if (scene.colours.rows() != 0 && scene.colours.rows() != n)
    throw Error(ErrorCode::InvalidArgument, "render: " + std::to_string(scene.colours.rows()) +
                                                " colours for " + std::to_string(n) + " vertices");
  if (options.width < 1 || options.height < 1 || options.width > kMaxSize ||
      options.height > kMaxSize)
    throw Error(ErrorCode::InvalidArgument, "render: size " + std::to_string(options.width) + "x" +
                                                std::to_string(options.height) +
                                                " is not within 1x1 to 8192x8192");
}

[[noreturn]] void gl_failed(const std::string& what) {
  throw Error(ErrorCode::RenderFailed, "render: " + what);
}

GLuint compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    gl_failed(std::string("a shader does not compile: ") + log);
  }
  return shader;
}

GLuint link(const char* vertex, const char* fragment) {
  const GLuint program = glCreateProgram();
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex), fs = compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    gl_failed(std::string("a program does not link: ") + log);
  }
  return program;
}

/// Position and normal of every corner of every face, interleaved (6 floats a corner).
std::vector<float> corners_of(const Eigen::MatrixX3d& S, const Eigen::MatrixX3i& F, bool radial) {
  std::vector<float> normals;
  if (radial) {
    for (Eigen::Index v = 0; v < S.rows(); ++v) {
      const Eigen::Vector3d n = S.row(v).normalized();
      normals.insert(normals.end(), {static_cast<float>(n(0)), static_cast<float>(n(1)),
                                     static_cast<float>(n(2))});
    }
  } else {
    normals = detail::unit_vertex_normals(S, F);
  }
  std::vector<float> out(static_cast<std::size_t>(F.rows()) * 18);
  std::size_t o = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(F(f, k));
      for (int c = 0; c < 3; ++c) out[o++] = static_cast<float>(S(F(f, k), c));
      for (int c = 0; c < 3; ++c) out[o++] = normals[v * 3 + c];
    }
  }
  return out;
}

/// The shapes centred on their common bounding box (unless `radial`: normals from the origin
/// need it where it is) and scaled by a power of two (exact) to a half-extent in [1, 2). The GPU
/// computes in float32, where a mesh far from the origin or far from unit size loses its shading
/// (its squared lengths overflow or cancel); the camera frames the shapes, so the picture is the
/// same. \pre every shape has finite coordinates.
std::vector<Eigen::MatrixX3d> unit_shapes(const std::vector<Eigen::MatrixX3d>& shapes,
                                          bool radial) {
  if (shapes.front().rows() == 0) return shapes;
  Eigen::RowVector3d lo = shapes.front().colwise().minCoeff();
  Eigen::RowVector3d hi = shapes.front().colwise().maxCoeff();
  for (const Eigen::MatrixX3d& S : shapes) {
    lo = lo.cwiseMin(S.colwise().minCoeff());
    hi = hi.cwiseMax(S.colwise().maxCoeff());
  }
  const Eigen::RowVector3d centre =
      radial ? Eigen::RowVector3d::Zero() : Eigen::RowVector3d(lo / 2 + hi / 2);  // no overflow
  const double half = radial ? std::max(hi.cwiseAbs().maxCoeff(), lo.cwiseAbs().maxCoeff())
                             : (hi / 2 - lo / 2).maxCoeff();
  const int exponent = half > 0 ? std::ilogb(half) : 0;
  std::vector<Eigen::MatrixX3d> out;
  out.reserve(shapes.size());
  for (const Eigen::MatrixX3d& S : shapes) {
    Eigen::MatrixX3d U = S.rowwise() - centre;
    out.push_back(U.unaryExpr([exponent](double x) { return std::ldexp(x, -exponent); }));
  }
  return out;
}

}  // namespace

struct Renderer::State {
  detail::EglContext context;
  RenderOptions options;
  detail::Camera camera;
  GLsizei corners = 0;
  std::size_t segments = 0;
  std::vector<Eigen::MatrixX3d> shapes;  ///< the key shapes (unit_shapes), uploaded on demand
  Eigen::MatrixX3i F;
  bool radial = false;
  /// The GPU buffers: each holds one shape (slot_shape, or kNoShape), last used at slot_used.
  std::vector<GLuint> shape_buffers;
  std::vector<std::size_t> slot_shape;
  std::vector<std::uint64_t> slot_used;
  std::uint64_t uses = 0;
  std::size_t uploads = 0;
  GLuint colour_buffer = 0, vao = 0, empty_vao = 0;
  GLuint surface = 0, outline = 0;
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0;
  GLuint resolve_fbo = 0, resolve_texture = 0;
  GLuint final_fbo = 0, final_colour = 0;
  bool vertex_colours = false;

  /// A GPU buffer holding shape k, uploaded into the least recently used slot when no slot holds
  /// it, never into the slot holding shape `keep` (the other shape the frame draws).
  GLuint shape_buffer(std::size_t k, std::size_t keep) {
    ++uses;
    const auto kept = [&](std::size_t i) { return slot_shape[i] == keep; };
    std::size_t pick = 0;
    for (std::size_t i = 0; i < slot_shape.size(); ++i) {
      if (slot_shape[i] == k) {
        slot_used[i] = uses;
        return shape_buffers[i];
      }
      // An empty slot was never used (0), so it is taken before any other.
      if (!kept(i) && (kept(pick) || slot_used[i] < slot_used[pick])) pick = i;
    }
    const std::vector<float> data = corners_of(shapes[k], F, radial);
    glBindBuffer(GL_ARRAY_BUFFER, shape_buffers[pick]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(),
                 GL_STATIC_DRAW);
    slot_shape[pick] = k;
    slot_used[pick] = uses;
    ++uploads;
    return shape_buffers[pick];
  }
};

Renderer::Renderer(const RenderScene& scene, const RenderOptions& options) {
  check_scene(scene, options);
  state_ = std::make_unique<State>();
  State& st = *state_;
  st.options = options;
  st.shapes = unit_shapes(scene.shapes, scene.radial_normals);
  st.F = scene.F;
  st.radial = scene.radial_normals;
  st.camera = detail::frame_camera(st.shapes, options.view,
                                   static_cast<double>(options.width) / options.height);
  st.corners = static_cast<GLsizei>(scene.F.rows() * 3);
  st.segments = scene.shapes.size() - 1;
  st.vertex_colours = scene.colours.rows() > 0;

  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (options.width > max_size || options.height > max_size)
    gl_failed("size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
              " is over this device's largest picture (" + std::to_string(max_size) + ")");

  st.surface = link(detail::kSurfaceVertexShader, detail::kSurfaceFragmentShader);
  st.outline = link(detail::kOutlineVertexShader, detail::kOutlineFragmentShader);

  const std::size_t shape_bytes = static_cast<std::size_t>(scene.F.rows()) * 18 * sizeof(float);
  const std::size_t slots =
      shape_bytes * st.shapes.size() <= options.resident_shape_bytes ? st.shapes.size() : 2;
  st.shape_buffers.assign(slots, 0);
  glGenBuffers(static_cast<GLsizei>(slots), st.shape_buffers.data());
  st.slot_shape.assign(slots, kNoShape);
  st.slot_used.assign(slots, 0);
  if (st.vertex_colours) {
    std::vector<float> colours(static_cast<std::size_t>(scene.F.rows()) * 9);
    for (Eigen::Index f = 0; f < scene.F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c)
          colours[static_cast<std::size_t>(f * 9 + k * 3 + c)] = scene.colours(scene.F(f, k), c);
    glGenBuffers(1, &st.colour_buffer);
    glBindBuffer(GL_ARRAY_BUFFER, st.colour_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(colours.size() * sizeof(float)),
                 colours.data(), GL_STATIC_DRAW);
  }
  glGenVertexArrays(1, &st.vao);
  glGenVertexArrays(1, &st.empty_vao);

  // The multisampled target, the texture it resolves into, and the final picture.
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  const GLsizei samples = std::clamp(options.samples, 0, max_samples);
  const GLsizei w = options.width, h = options.height;
  glGenRenderbuffers(1, &st.msaa_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, st.msaa_colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
  glGenRenderbuffers(1, &st.msaa_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, st.msaa_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
  glGenFramebuffers(1, &st.msaa_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, st.msaa_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, st.msaa_colour);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, st.msaa_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    gl_failed("the multisampled framebuffer is incomplete");

  glGenTextures(1, &st.resolve_texture);
  glBindTexture(GL_TEXTURE_2D, st.resolve_texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, w, h);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glGenFramebuffers(1, &st.resolve_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, st.resolve_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, st.resolve_texture,
                         0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    gl_failed("the resolve framebuffer is incomplete");

  glGenRenderbuffers(1, &st.final_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, st.final_colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glGenFramebuffers(1, &st.final_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, st.final_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, st.final_colour);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    gl_failed("the picture's framebuffer is incomplete");
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    gl_failed("setting up the buffers failed (GL error " + std::to_string(e) + ")");
}

Renderer::~Renderer() {
  if (!state_) return;
  State& st = *state_;
  try {
    st.context.make_current();  // its objects are deleted in its own context
  } catch (const Error&) {
    return;  // the context goes with the state, and its objects with it
  }
  glDeleteFramebuffers(1, &st.final_fbo);
  glDeleteRenderbuffers(1, &st.final_colour);
  glDeleteFramebuffers(1, &st.resolve_fbo);
  glDeleteTextures(1, &st.resolve_texture);
  glDeleteFramebuffers(1, &st.msaa_fbo);
  glDeleteRenderbuffers(1, &st.msaa_depth);
  glDeleteRenderbuffers(1, &st.msaa_colour);
  glDeleteVertexArrays(1, &st.empty_vao);
  glDeleteVertexArrays(1, &st.vao);
  if (st.colour_buffer != 0) glDeleteBuffers(1, &st.colour_buffer);
  glDeleteBuffers(static_cast<GLsizei>(st.shape_buffers.size()), st.shape_buffers.data());
  glDeleteProgram(st.outline);
  glDeleteProgram(st.surface);
}

std::size_t Renderer::uploads() const { return state_->uploads; }

std::string Renderer::device() const {
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return (name != nullptr ? std::string(name) : std::string("unknown")) + " (EGL " +
         state_->context.platform() + ")";
}

Image Renderer::render(double t) {
  if (!(t >= 0 && t <= 1))
    throw Error(ErrorCode::InvalidArgument,
                "render: t = " + std::to_string(t) + " is not in [0, 1]");
  State& st = *state_;
  st.context.make_current();  // another renderer of this thread may have drawn since
  const RenderOptions& o = st.options;
  // Segment k of K blends shape k into shape k + 1; a still scene has one shape and no segment.
  std::size_t k = 0;
  float s = 0;
  if (st.segments > 0) {
    const double x = t * static_cast<double>(st.segments);
    k = std::min(static_cast<std::size_t>(x), st.segments - 1);
    s = static_cast<float>(x - static_cast<double>(k));
  }
  const std::size_t next = std::min(k + 1, st.shapes.size() - 1);
  const GLuint first = st.shape_buffer(k, next), second = st.shape_buffer(next, k);

  glBindFramebuffer(GL_FRAMEBUFFER, st.msaa_fbo);
  glViewport(0, 0, o.width, o.height);
  glClearColor(0, 0, 0, 0);
  glClearDepthf(1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glUseProgram(st.surface);
  glUniformMatrix4fv(glGetUniformLocation(st.surface, "view"), 1, GL_FALSE, st.camera.view.data());
  glUniformMatrix4fv(glGetUniformLocation(st.surface, "projection"), 1, GL_FALSE,
                     st.camera.projection.data());
  glUniform1f(glGetUniformLocation(st.surface, "s"), s);
  glUniform1f(glGetUniformLocation(st.surface, "t"), static_cast<float>(t));
  glUniform3fv(glGetUniformLocation(st.surface, "colour_a"), 1, o.colour_a.data());
  glUniform3fv(glGetUniformLocation(st.surface, "colour_b"), 1, o.colour_b.data());
  glUniform1i(glGetUniformLocation(st.surface, "vertex_colours"), st.vertex_colours ? 1 : 0);
  glUniform1i(glGetUniformLocation(st.surface, "wire"), o.wire ? 1 : 0);
  glUniform1i(glGetUniformLocation(st.surface, "facets"), o.flat ? 1 : 0);
  glBindVertexArray(st.vao);
  const auto stride = static_cast<GLsizei>(6 * sizeof(float));
  const auto* normal_offset = reinterpret_cast<const void*>(3 * sizeof(float));
  glBindBuffer(GL_ARRAY_BUFFER, first);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, normal_offset);
  glBindBuffer(GL_ARRAY_BUFFER, second);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride, normal_offset);
  for (GLuint a = 0; a < 4; ++a) glEnableVertexAttribArray(a);
  if (st.vertex_colours) {
    glBindBuffer(GL_ARRAY_BUFFER, st.colour_buffer);
    glVertexAttribPointer(4, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(4);
  } else {
    glDisableVertexAttribArray(4);
    glVertexAttrib3f(4, 0, 0, 0);
  }
  glDrawArrays(GL_TRIANGLES, 0, st.corners);

  glBindFramebuffer(GL_READ_FRAMEBUFFER, st.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, st.resolve_fbo);
  glBlitFramebuffer(0, 0, o.width, o.height, 0, 0, o.width, o.height, GL_COLOR_BUFFER_BIT,
                    GL_NEAREST);

  glBindFramebuffer(GL_FRAMEBUFFER, st.final_fbo);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(st.outline);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, st.resolve_texture);
  glUniform1i(glGetUniformLocation(st.outline, "picture"), 0);
  glUniform2f(glGetUniformLocation(st.outline, "texel"), 1.0f / static_cast<float>(o.width),
              1.0f / static_cast<float>(o.height));
  glUniform1f(glGetUniformLocation(st.outline, "width"), std::max(0.0f, o.outline_pixels));
  glUniform3fv(glGetUniformLocation(st.outline, "background"), 1, o.background.data());
  glUniform3fv(glGetUniformLocation(st.outline, "outline"), 1, o.outline.data());
  glBindVertexArray(st.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);

  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(o.width) * o.height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, o.width, o.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    gl_failed("drawing failed (GL error " + std::to_string(e) + ")");

  // GL's rows go bottom to top; the image's top to bottom.
  Image image{o.width, o.height, std::vector<std::uint8_t>(rgba.size() / 4 * 3)};
  for (int y = 0; y < o.height; ++y) {
    const std::uint8_t* src =
        rgba.data() + static_cast<std::size_t>(o.height - 1 - y) * o.width * 4;
    std::uint8_t* dst = image.rgb.data() + static_cast<std::size_t>(y) * o.width * 3;
    for (int x = 0; x < o.width; ++x)
      for (int c = 0; c < 3; ++c) dst[x * 3 + c] = src[x * 4 + c];
  }
  return image;
}

std::vector<Image> render_frames(const RenderScene& scene, const RenderOptions& options,
                                 const std::vector<double>& times) {
  Renderer renderer(scene, options);
  std::vector<Image> frames;
  frames.reserve(times.size());
  for (const double t : times) frames.push_back(renderer.render(t));
  return frames;
}

}  // namespace spheremorph
