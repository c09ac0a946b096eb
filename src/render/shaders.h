// shaders.h: the GLSL ES 3.00 programs of the renderer.
//
// The surface program blends two key shapes by s in the vertex shader (the paper's P(t) =
// (1 − s) P0 + s P1, on the GPU), lights it with a key and a fill light and a soft highlight, and
// can draw the triangles' edges (from each corner's barycentric coordinate, which the vertex
// shader derives from gl_VertexID on the unindexed triangles) and facets (the normal from the
// screen-space derivatives of the eye position). The outline program composites the multisampled
// picture over the background with a ring of `width` pixels around the silhouette.
#pragma once

namespace spheremorph::detail {

inline constexpr const char* kSurfaceVertexShader = R"(#version 300 es
layout(location = 0) in vec3 p0;
layout(location = 1) in vec3 n0;
layout(location = 2) in vec3 p1;
layout(location = 3) in vec3 n1;
layout(location = 4) in vec3 colour;
uniform mat4 view;
uniform mat4 projection;
uniform float s;             // the blend of this segment
uniform float t;             // the whole morph's time, for the side colours
uniform vec3 colour_a;
uniform vec3 colour_b;
uniform bool vertex_colours;
out vec3 eye_position;
out vec3 eye_normal;
out vec3 base_colour;
out vec3 barycentric;
void main() {
  vec3 p = mix(p0, p1, s);
  vec3 n = mix(n0, n1, s);
  vec4 e = view * vec4(p, 1.0);
  eye_position = e.xyz;
  eye_normal = mat3(view) * n;
  base_colour = vertex_colours ? colour : mix(colour_a, colour_b, t);
  int k = gl_VertexID % 3;
  barycentric = vec3(k == 0, k == 1, k == 2);
  gl_Position = projection * e;
}
)";

inline constexpr const char* kSurfaceFragmentShader = R"(#version 300 es
precision highp float;
in vec3 eye_position;
in vec3 eye_normal;
in vec3 base_colour;
in vec3 barycentric;
uniform bool wire;
uniform bool facets;
out vec4 fragment;
void main() {
  vec3 n = facets ? cross(dFdx(eye_position), dFdy(eye_position)) : eye_normal;
  n = length(n) > 0.0 ? normalize(n) : vec3(0.0, 0.0, 1.0);
  vec3 v = normalize(-eye_position);
  if (dot(n, v) < 0.0) n = -n;  // light both sides: merged meshes may show a back face
  vec3 key = normalize(vec3(0.45, 0.75, 0.55));
  vec3 fill = normalize(vec3(-0.7, 0.1, 0.4));
  float light = 0.28 + 0.62 * max(dot(n, key), 0.0) + 0.22 * max(dot(n, fill), 0.0);
  float highlight = 0.18 * pow(max(dot(n, normalize(key + v)), 0.0), 48.0);
  vec3 c = base_colour * light + vec3(highlight);
  if (wire) {
    vec3 d = fwidth(barycentric);
    vec3 a = smoothstep(0.25 * d, 1.25 * d, barycentric);  // about a pixel wide
    c = mix(0.35 * c, c, min(min(a.x, a.y), a.z));
  }
  fragment = vec4(min(c, vec3(1.0)), 1.0);
}
)";

inline constexpr const char* kOutlineVertexShader = R"(#version 300 es
out vec2 uv;
void main() {
  // One triangle over the whole picture.
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  uv = 0.5 * p + 0.5;
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

inline constexpr const char* kOutlineFragmentShader = R"(#version 300 es
precision highp float;
in vec2 uv;
uniform sampler2D picture;  // premultiplied: the surface over a transparent black
uniform vec2 texel;
uniform float width;
uniform vec3 background;
uniform vec3 outline;
out vec4 fragment;
void main() {
  vec4 c = texture(picture, uv);
  // The coverage within `width` pixels: 1 inside and next to the surface, 0 far from it.
  float near = c.a;
  int r = int(ceil(width));
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      float w = clamp(width + 0.5 - length(vec2(dx, dy)), 0.0, 1.0);
      near = max(near, w * texture(picture, uv + vec2(dx, dy) * texel).a);
    }
  }
  // The surface over the outline ring over the background.
  vec3 rgb = c.rgb + outline * max(near - c.a, 0.0) + background * (1.0 - max(near, c.a));
  fragment = vec4(rgb, 1.0);
}
)";

}  // namespace spheremorph::detail
