#include "render/gl/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include "daylight/error.hpp"
#include "render/gl/shader_util.hpp"
#include "render/tone_glsl.hpp"

namespace render::gl {
namespace {

// Buffer bindings (std430 SSBOs) and the per-frame uniform block.
enum Binding : GLuint {
  kPositions = 0, kNormals = 1, kReflectance = 2, kTransfer = 3, kGround = 4, kVisibility = 5, kBounce = 6,
  kSkySh = 7, kBackTransfer = 8, kBackGround = 9, kBackVisibility = 10, kBackBounce = 11, kPaneOptics = 12,
  kTrianglePane = 13, kBindingCount = 14
};
enum FlagBits : int {
  kFlagGround = 1, kFlagBounce = 2, kFlagSkyTerm = 4, kFlagSunTerm = 8, kFlagDrawSky = 16, kFlagSunDisc = 32,
  kFlagBackTransfer = 64, kFlagBackVisibility = 128, kFlagBackBounce = 256, kFlagSunTau = 512,
  kFlagPaneReflection = 1024, kFlagBackGround = 2048, kFlagPhysicalPenumbra = 4096
};

// std140 layout of `Frame` (all vec4/mat4: no padding surprises). 320 bytes.
struct FrameBlock {
  float view_proj[16];
  float inv_view_proj[16];
  float light_view_proj[16];
  float camera_pos[4];
  float sun[4];        // xyz unit direction, w = E_vn (lx), 0 when the sun term is off
  float light[4];      // x = L_g (cd/m²), y = cos(sun radius), z = L_disc (cd/m²), w = normal offset (m)
  std::int32_t flags[4];  // x = n², y = reflectance components, z = shadow mode, w = FlagBits
  float sky_grad[4];   // a, b, N·Lz, formula
  float sky_ind[4];    // f0, c, d, e
  float sky_sun[4];    // sky model's sun direction, L_g for the background below the horizon
  float misc[4];       // x = PCF radius (Fixed) or minimum penumbra radius (Physical), texels; y = 1 / map
                       // size; z = penumbra radius in texels per unit of depth difference, (D_m tan r)/texel_m;
                       // w = maximum penumbra radius, texels
};
static_assert(sizeof(FrameBlock) == 320);

constexpr std::string_view kFrameBlockGlsl = R"GLSL(
layout(std140, binding = 0) uniform Frame {
  mat4 u_view_proj;
  mat4 u_inv_view_proj;
  mat4 u_light_view_proj;
  vec4 u_camera_pos;
  vec4 u_sun;
  vec4 u_light;
  ivec4 u_flags;
  vec4 u_sky_grad;
  vec4 u_sky_ind;
  vec4 u_sky_sun;
  vec4 u_misc;
};
)GLSL";

constexpr std::string_view kVertexBuffersGlsl = R"GLSL(
layout(std430, binding = 0) readonly buffer Positions { float b_pos[]; };
layout(std430, binding = 1) readonly buffer Normals { float b_nrm[]; };
layout(std430, binding = 2) readonly buffer Reflectance { float b_refl[]; };
layout(std430, binding = 3) readonly buffer Transfer { float b_transfer[]; };
layout(std430, binding = 4) readonly buffer Ground { float b_ground[]; };
layout(std430, binding = 5) readonly buffer Visibility { float b_vis[]; };
layout(std430, binding = 6) readonly buffer Bounce { float b_bounce[]; };
layout(std430, binding = 7) readonly buffer SkySh { float b_sky_sh[]; };
layout(std430, binding = 8) readonly buffer BackTransfer { float b_back_transfer[]; };
layout(std430, binding = 9) readonly buffer BackGround { float b_back_ground[]; };
layout(std430, binding = 10) readonly buffer BackVisibility { float b_back_vis[]; };
layout(std430, binding = 11) readonly buffer BackBounce { float b_back_bounce[]; };
vec3 vertex_position(uint v) { return vec3(b_pos[3u * v], b_pos[3u * v + 1u], b_pos[3u * v + 2u]); }
vec3 vertex_normal(uint v) { return vec3(b_nrm[3u * v], b_nrm[3u * v + 1u], b_nrm[3u * v + 2u]); }
)GLSL";

std::string scene_vertex_source() {
  std::string s = "#version 450 core\n";
  s += kFrameBlockGlsl;
  s += kVertexBuffersGlsl;
  s += R"GLSL(
out vec3 v_world;
out vec3 v_normal;
out vec3 v_albedo;
out float v_sky;     // Σ L_i T_i + L_g T_g  (cd/m², before ρ)
out float v_vis;
out float v_bounce;
out float v_sky_back;  // the same of the back side (SceneBuffers::back_*; the front's without them)
out float v_vis_back;
out float v_bounce_back;
void main() {
  uint v = uint(gl_VertexID);
  vec3 p = vertex_position(v);
  v_world = p;
  v_normal = vertex_normal(v);
  v_albedo = u_flags.y == 3 ? vec3(b_refl[3u * v], b_refl[3u * v + 1u], b_refl[3u * v + 2u]) : vec3(b_refl[v]);
  float sky = 0.0;
  if ((u_flags.w & 4) != 0) {
    uint n = uint(u_flags.x);
    uint base = v * n;
    for (uint i = 0u; i < n; ++i) sky += b_sky_sh[i] * b_transfer[base + i];
    if ((u_flags.w & 1) != 0) sky += u_light.x * b_ground[v];
  }
  v_sky = sky;
  v_vis = u_flags.z == 2 ? b_vis[v] : 1.0;
  v_bounce = (u_flags.w & 2) != 0 ? b_bounce[v] : 0.0;
  v_sky_back = sky;
  if ((u_flags.w & 4) != 0 && (u_flags.w & 64) != 0) {
    uint n = uint(u_flags.x);
    uint base = v * n;
    float back = 0.0;
    for (uint i = 0u; i < n; ++i) back += b_sky_sh[i] * b_back_transfer[base + i];
    if ((u_flags.w & 2048) != 0) back += u_light.x * b_back_ground[v];
    v_sky_back = back;
  }
  v_vis_back = u_flags.z == 2 && (u_flags.w & 128) != 0 ? b_back_vis[v] : v_vis;
  v_bounce_back = (u_flags.w & 2) != 0 && (u_flags.w & 256) != 0 ? b_back_bounce[v] : v_bounce;
  gl_Position = u_view_proj * vec4(p, 1.0);
}
)GLSL";
  return s;
}

// `n` points of a Vogel disc in the unit disc (Vogel 1979, "A better way to construct the sunflower head",
// Math. Biosci. 44: ρ_i = √((i + ½)/n), φ_i = i·π(3 − √5)): fixed and deterministic, even density without
// the clumps of random points, as a GLSL `const vec2 name[n]`.
std::string vogel_disc_glsl(const char* name, int n) {
  std::string s = "const vec2 " + std::string(name) + "[" + std::to_string(n) + "] = vec2[](";
  const double golden_angle_rad = dl::kPi * (3.0 - std::sqrt(5.0));
  char buf[64];
  for (int i = 0; i < n; ++i) {
    const double rho = std::sqrt((i + 0.5) / n), phi = i * golden_angle_rad;
    std::snprintf(buf, sizeof buf, "%svec2(%.8f, %.8f)", i ? ", " : "", rho * std::cos(phi), rho * std::sin(phi));
    s += buf;
  }
  s += ");\n";
  return s;
}

std::string scene_fragment_source() {
  std::string s = "#version 450 core\n";
  s += kFrameBlockGlsl;
  s += vogel_disc_glsl("kBlockerDisc", 16);
  s += vogel_disc_glsl("kPenumbraDisc", 32);
  s += R"GLSL(
layout(binding = 0) uniform sampler2DShadow u_shadow_map;
layout(binding = 1) uniform sampler2D u_sun_tau;
layout(binding = 2) uniform sampler2D u_shadow_depth;  // the same texture through a sampler without comparison
layout(binding = 3) uniform sampler2D u_screen_sun;    // SunShadow::Screen: per pixel, row 0 at the bottom
in vec3 v_world;
in vec3 v_normal;
in vec3 v_albedo;
in float v_sky;
in float v_vis;
in float v_bounce;
in float v_sky_back;
in float v_vis_back;
in float v_bounce_back;
layout(location = 0) out vec4 o_hdr;
const float kInvPi = 0.31830988618379067;
// Receiver-plane depth gradient dz/d(u, v) in the shadow map [Isidoro 2006, GDC "Shadow Mapping: GPU-based
// Tips and Techniques"]: from the screen derivatives (dwx, dwy) of the world position, the plane of the
// triangle in (u, v, z) ∈ [0, 1]³. The map's frustum is as deep as it is wide, so the gradient is the
// receiver's slope against the sun's view in m/m: clamped to 10 (surfaces within ~6° of the sun's
// direction), 0 where the triangle is seen edge-on (no plane to follow).
vec2 receiver_plane_gradient(vec3 dwx, vec3 dwy) {
  vec3 du = 0.5 * (mat3(u_light_view_proj) * dwx);
  vec3 dv = 0.5 * (mat3(u_light_view_proj) * dwy);
  float det = du.x * dv.y - du.y * dv.x;
  if (abs(det) < 1e-20) return vec2(0.0);
  vec2 g = vec2(du.z * dv.y - dv.z * du.y, dv.z * du.x - du.z * dv.x) / det;
  float len = length(g);
  return len > 10.0 ? g * (10.0 / len) : g;
}
// Physical penumbra (renderer.hpp, SunPenumbra::Physical; Fernando 2005 PCSS): blocker search, then the
// sun's disc projected on the mean blocker depth, filtered by bilinear comparisons on the receiver plane.
// Depths are in map units [0, 1]; u_misc.z turns a depth difference into a penumbra radius in texels.
float pcss_visibility(vec3 q, vec2 dz_duv) {
  float texel = u_misc.y;
  float r_min = max(u_misc.x, 0.5);
  float search = clamp(q.z * u_misc.z, r_min, u_misc.w) * texel;
  float z_sum = 0.0;
  int blockers = 0;
  for (int i = 0; i < 16; ++i) {
    vec2 o = kBlockerDisc[i] * search;
    float z = texture(u_shadow_depth, q.xy + o).r;
    if (z < q.z + dot(dz_duv, o)) {
      z_sum += z;
      ++blockers;
    }
  }
  if (blockers == 0) return 1.0;
  float radius = clamp((q.z - z_sum / float(blockers)) * u_misc.z, r_min, u_misc.w) * texel;
  float sum = 0.0;
  for (int i = 0; i < 32; ++i) {
    vec2 o = kPenumbraDisc[i] * radius;
    sum += texture(u_shadow_map, vec3(q.xy + o, q.z + dot(dz_duv, o)));
  }
  return sum * (1.0 / 32.0);
}
// Shadow-map visibility times the panes' τ(θ_sun) between the receiver and the sun (bilinear at the
// kernel's centre).
float shadow_map_visibility(vec3 n, vec3 dwx, vec3 dwy) {
  vec3 p = v_world + n * u_light.w;  // normal offset against acne
  vec4 lp = u_light_view_proj * vec4(p, 1.0);
  vec3 q = lp.xyz / lp.w * 0.5 + 0.5;
  if (any(lessThan(q, vec3(0.0))) || any(greaterThan(q, vec3(1.0)))) return 1.0;
  float vis;
  if ((u_flags.w & 4096) != 0) {
    vis = pcss_visibility(q, receiver_plane_gradient(dwx, dwy));
  } else {
    int r = int(u_misc.x);
    float texel = u_misc.y;
    float sum = 0.0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) sum += texture(u_shadow_map, vec3(q.xy + vec2(dx, dy) * texel, q.z));
    vis = sum / float((2 * r + 1) * (2 * r + 1));
  }
  if ((u_flags.w & 512) != 0) vis *= texture(u_sun_tau, q.xy).r;
  return vis;
}
void main() {
  vec3 n = normalize(v_normal);
  float sky = v_sky, vertex_vis = v_vis, bounce = v_bounce;
  // Seen from the back: the camera and n on opposite sides of the triangle's plane (g, from the
  // derivatives of the position; its sign does not matter).
  vec3 dwx = dFdx(v_world), dwy = dFdy(v_world);  // here, in uniform control flow
  vec3 g = cross(dwx, dwy);
  if (dot(n, g) * dot(g, u_camera_pos.xyz - v_world) < 0.0) {
    n = -n;
    sky = v_sky_back;
    vertex_vis = v_vis_back;
    bounce = v_bounce_back;
  }
  // Irradiance-like quantity per unit ρ: sky part (already Σ L_i T_i, i.e. E/π) + sun parts / π.
  float e_over_pi = sky;
  float e_vn = u_sun.w;
  if (e_vn > 0.0) {
    vec3 s = u_sun.xyz;
    float cos_i = max(dot(n, s), 0.0);
    if ((u_flags.w & 8) != 0 && cos_i > 0.0) {
      float vis = 1.0;
      if (u_flags.z == 1) vis = shadow_map_visibility(n, dwx, dwy);
      else if (u_flags.z == 2) vis = clamp(vertex_vis, 0.0, 1.0);
      else if (u_flags.z == 3) vis = texelFetch(u_screen_sun, ivec2(gl_FragCoord.xy), 0).r;
      e_over_pi += kInvPi * e_vn * cos_i * vis;
    }
    if ((u_flags.w & 2) != 0) e_over_pi += kInvPi * e_vn * bounce;
  }
  vec3 rgb = v_albedo * e_over_pi;
  float y = u_flags.y == 3 ? dot(rgb, vec3(0.2126, 0.7152, 0.0722)) : rgb.r;
  o_hdr = vec4(rgb, y);
}
)GLSL";
  return s;
}

// Positions only, through `matrix` (u_light_view_proj: shadow and sun-transmittance passes; u_view_proj: panes).
std::string position_vertex_source(std::string_view matrix) {
  std::string s = "#version 450 core\n";
  s += kFrameBlockGlsl;
  s += kVertexBuffersGlsl;
  s += "out vec3 v_world;\nvoid main() {\n  v_world = vertex_position(uint(gl_VertexID));\n  gl_Position = ";
  s += matrix;
  s += " * vec4(v_world, 1.0);\n}\n";
  return s;
}

// The panes' optics: per pane kPaneTableNodes nodes of (τ, R) uniform in √c, c = |cos θ|, linear between them
// (pane_optics_at is the same on the CPU); gl_PrimitiveID counts the triangles of the pane draw.
std::string pane_glsl() {
  std::string s = "const int kPaneNodes = " + std::to_string(kPaneTableNodes) + ";\n";
  s += R"GLSL(
layout(std430, binding = 12) readonly buffer PaneOptics { float b_pane_optics[]; };
layout(std430, binding = 13) readonly buffer TrianglePane { int b_triangle_pane[]; };
in vec3 v_world;
vec2 pane_optics(float c) {
  float x = sqrt(clamp(c, 0.0, 1.0)) * float(kPaneNodes - 1);
  int j = min(int(x), kPaneNodes - 2);
  float f = x - float(j);
  int base = 2 * (b_triangle_pane[gl_PrimitiveID] * kPaneNodes + j);
  return mix(vec2(b_pane_optics[base], b_pane_optics[base + 1]), vec2(b_pane_optics[base + 2], b_pane_optics[base + 3]), f);
}
// The pane's geometric unit normal (either orientation: τ and R depend on |cos θ| only).
vec3 pane_normal() {
  vec3 g = cross(dFdx(v_world), dFdy(v_world));
  float len = length(g);
  return len > 0.0 ? g / len : vec3(0.0, 0.0, 1.0);
}
)GLSL";
  return s;
}

// Background luminance of direction `dir` (cd/m²): the analytic sky and the sun's disc, as flags say.
constexpr std::string_view kBackgroundGlsl = R"GLSL(
float background_luminance(vec3 dir) {
  float y = daylight_sky_luminance(dir, int(u_sky_grad.w), u_sky_grad, u_sky_ind, u_sky_sun);
  if ((u_flags.w & 32) != 0 && u_sun.w > 0.0 && dot(dir, u_sun.xyz) >= u_light.y) y += u_light.z;
  return y;
}
)GLSL";

// Panes over the opaque image: dst = src0 + src1 · dst (dual-source blending), src1 = τ(θ) at the view
// angle, src0 = R(θ) × the background in the mirror direction.
std::string pane_fragment_source() {
  std::string s = "#version 450 core\n";
  s += kFrameBlockGlsl;
  s += sky_shader_glsl();
  s += kBackgroundGlsl;
  s += pane_glsl();
  s += R"GLSL(
layout(location = 0, index = 0) out vec4 o_add;
layout(location = 0, index = 1) out vec4 o_factor;
void main() {
  vec3 d = normalize(v_world - u_camera_pos.xyz);
  vec3 g = pane_normal();
  vec2 optics = pane_optics(abs(dot(d, g)));
  float y = 0.0;
  if ((u_flags.w & 1024) != 0 && optics.y > 0.0) y = optics.y * background_luminance(reflect(d, g));
  o_add = vec4(vec3(y), y);
  o_factor = vec4(optics.x);
}
)GLSL";
  return s;
}

// Sun-transmittance map: multiplicative blending of τ(θ_sun) over the panes nearer the sun than the first
// opaque surface (depth test against the shadow map's depth).
std::string pane_sun_fragment_source() {
  std::string s = "#version 450 core\n";
  s += kFrameBlockGlsl;
  s += pane_glsl();
  s += R"GLSL(
layout(location = 0) out vec4 o_tau;
void main() { o_tau = vec4(pane_optics(abs(dot(pane_normal(), u_sun.xyz))).x); }
)GLSL";
  return s;
}

constexpr std::string_view kShadowFragment = R"GLSL(#version 450 core
void main() {}
)GLSL";

std::string sky_fragment_source() {
  std::string s = "#version 450 core\n";
  s += kFrameBlockGlsl;
  s += sky_shader_glsl();
  s += kBackgroundGlsl;
  s += R"GLSL(
in vec2 v_ndc;
layout(location = 0) out vec4 o_hdr;
void main() {
  vec4 a = u_inv_view_proj * vec4(v_ndc, -1.0, 1.0);
  vec4 b = u_inv_view_proj * vec4(v_ndc, 1.0, 1.0);
  vec3 dir = normalize(b.xyz / b.w - a.xyz / a.w);
  float y = (u_flags.w & 16) != 0 ? background_luminance(dir) : 0.0;
  o_hdr = vec4(vec3(y), y);
}
)GLSL";
  return s;
}

// Full-screen triangle at the far plane (depth 1): drawn after the scene with GL_LEQUAL.
std::string sky_vertex_source() { return std::string(fullscreen_vertex_glsl()); }

std::string tone_fragment_source(const std::string& tone_source, bool encode_srgb) {
  std::string s = "#version 450 core\n";
  s += "layout(binding = 0) uniform sampler2D u_hdr;\nlayout(location = 0) out vec4 o_color;\n";
  s += tone_source;
  s += R"GLSL(
float render_gl_srgb_encode(float c) {  // IEC 61966-2-1 §5.2 eq. (5)
  c = clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
void main() {
  vec4 h = texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0);
  vec3 d = clamp(tone_map(h.rgb, h.a), 0.0, 1.0);
)GLSL";
  if (encode_srgb)
    s += "  d = vec3(render_gl_srgb_encode(d.r), render_gl_srgb_encode(d.g), render_gl_srgb_encode(d.b));\n";
  s += "  o_color = vec4(d, 1.0);\n}\n";
  return s;
}

void to_floats(const glm::dmat4& m, float* out) {
  const double* p = glm::value_ptr(m);
  for (int i = 0; i < 16; ++i) out[i] = static_cast<float>(p[i]);
}

struct CameraMatrices {
  glm::dmat4 view_proj, inv_view_proj;
};

CameraMatrices camera_matrices(const Camera& camera, const Bounds& bounds, double aspect) {
  const Vec3 forward = camera.target - camera.position;
  const double distance = glm::length(forward);
  if (!(distance > 0.0) || !std::isfinite(distance))
    throw dl::InvalidArgument("camera target must differ from the camera position");
  if (!(camera.vertical_fov_rad > 0.0 && camera.vertical_fov_rad < dl::kPi))
    dl::require_in_range("camera vertical fov", camera.vertical_fov_rad, 1e-6, dl::kPi - 1e-6, "rad");
  Vec3 up = camera.up;
  if (glm::length(glm::cross(forward / distance, glm::normalize(up))) < 1e-6)
    up = std::abs(forward.z) > 0.0 ? Vec3{0.0, 1.0, 0.0} : Vec3{0.0, 0.0, 1.0};
  const double to_center = glm::length(bounds.center() - camera.position);
  const double radius = std::max(bounds.radius(), 1e-3);
  double far_m = camera.far_m > 0.0 ? camera.far_m : (to_center + radius) * 1.05 + 1e-3;
  double near_m = camera.near_m > 0.0 ? camera.near_m : std::max((to_center - radius) * 0.9, far_m * 1e-5);
  if (near_m >= far_m) near_m = far_m * 1e-5;
  const glm::dmat4 view = glm::lookAt(camera.position, camera.target, up);
  const glm::dmat4 proj = glm::perspective(camera.vertical_fov_rad, aspect, near_m, far_m);
  CameraMatrices m;
  m.view_proj = proj * view;
  m.inv_view_proj = glm::inverse(m.view_proj);
  return m;
}

// A size × size texture of the sun's view (shadow depth, sun transmittance): bilinear, clamped at the edges.
unsigned create_light_texture(const Functions& gl, GLenum internal_format, int size) {
  unsigned t = 0;
  gl.CreateTextures(GL_TEXTURE_2D, 1, &t);
  gl.TextureStorage2D(t, 1, internal_format, size, size);
  gl.TextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

void check_gl(const Functions& gl, const char* where) {
  const GLenum err = gl.GetError();
  if (err != GL_NO_ERROR) throw ContextError(std::string("GL error ") + std::to_string(err) + " in " + where);
}

}  // namespace

// ---- free functions -----------------------------------------------------------------------------------
Bounds bounds_of(std::span<const float> positions) {
  Bounds b;
  if (positions.size() < 3) return b;
  b.min = Vec3{std::numeric_limits<double>::infinity()};
  b.max = Vec3{-std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i + 2 < positions.size(); i += 3) {
    const Vec3 p{positions[i], positions[i + 1], positions[i + 2]};
    b.min = glm::min(b.min, p);
    b.max = glm::max(b.max, p);
  }
  return b;
}

Bounds focus_bounds_of(std::span<const float> positions) {
  const Bounds all = bounds_of(positions);
  const double threshold = all.min.z + 1e-3 * glm::length(all.max - all.min);
  Bounds b;
  b.min = Vec3{std::numeric_limits<double>::infinity()};
  b.max = Vec3{-std::numeric_limits<double>::infinity()};
  bool any = false;
  for (std::size_t i = 0; i + 2 < positions.size(); i += 3) {
    const Vec3 p{positions[i], positions[i + 1], positions[i + 2]};
    if (p.z <= threshold) continue;
    b.min = glm::min(b.min, p);
    b.max = glm::max(b.max, p);
    any = true;
  }
  if (!any) return all;
  b.min.z = all.min.z;  // keep the ground the objects stand on
  return b;
}

Camera frame_bounds(const Bounds& bounds, double aspect, double vertical_fov_rad) {
  dl::require_in_range("vertical fov", vertical_fov_rad, 1e-6, dl::kPi - 1e-6, "rad");
  if (!(aspect > 0.0)) dl::require_in_range("aspect ratio", aspect, 1e-6, 1e6);
  Camera c;
  c.vertical_fov_rad = vertical_fov_rad;
  const double radius = std::max(bounds.radius(), 1e-3);
  const double horizontal_fov = 2.0 * std::atan(std::tan(0.5 * vertical_fov_rad) * aspect);
  const double half_fov = 0.5 * std::min(vertical_fov_rad, horizontal_fov);
  const double distance = radius / std::sin(half_fov);
  // Looking from azimuth 200° (south-south-west), 25° above the horizon, toward the centre.
  const Vec3 from = dl::direction_from_horizontal(dl::deg_to_rad(25.0), dl::deg_to_rad(200.0));
  c.target = bounds.center();
  c.position = c.target + from * distance;
  c.up = Vec3{0.0, 0.0, 1.0};
  return c;
}

std::vector<float> pane_optics_table(const dl::Glazing& pane) {
  std::vector<float> table(2 * static_cast<std::size_t>(kPaneTableNodes));
  for (int j = 0; j < kPaneTableNodes; ++j) {
    const double u = static_cast<double>(j) / (kPaneTableNodes - 1);
    const double c = u * u;
    table[2 * static_cast<std::size_t>(j)] = static_cast<float>(pane.transmittance(c));
    table[2 * static_cast<std::size_t>(j) + 1] = static_cast<float>(pane.reflectance(c));
  }
  return table;
}

double pane_optics_at(std::span<const float> table, double abs_cos_incidence, int component) {
  if (table.size() != 2 * static_cast<std::size_t>(kPaneTableNodes) || (component != 0 && component != 1))
    throw dl::InvalidArgument("pane optics table: expected 2 × " + std::to_string(kPaneTableNodes) +
                              " values and component 0 (τ) or 1 (R)");
  const double x = std::sqrt(std::clamp(std::isnan(abs_cos_incidence) ? 0.0 : abs_cos_incidence, 0.0, 1.0)) * (kPaneTableNodes - 1);
  const int j = std::min(static_cast<int>(x), kPaneTableNodes - 2);
  const double f = x - j;
  const auto at = [&](int node) { return static_cast<double>(table[2 * static_cast<std::size_t>(node) + static_cast<std::size_t>(component)]); };
  return (1.0 - f) * at(j) + f * at(j + 1);
}

ToneShader linear_tone_shader(double white_cd_m2) {
  dl::require_in_range("white luminance", white_cd_m2, 1e-9, 1e12, "cd/m2");
  ToneShader t;
  t.source = "uniform float u_scale;\nvec3 tone_map(vec3 rgb, float y) { return rgb * u_scale; }\n";
  t.uniforms = {{"u_scale", static_cast<float>(1.0 / white_cd_m2)}};
  return t;
}

ToneShader tone_shader(const render::ToneCurve& curve) {
  ToneShader t;
  t.source = std::string(render::tone_glsl_source());
  t.source += "uniform float u_k0, u_k1, u_k2, u_k3;\n"
              "vec3 tone_map(vec3 rgb, float y) {\n  return daylight_display_encode(daylight_tone_map(rgb, " +
              std::to_string(static_cast<int>(curve.op)) + ", vec4(u_k0, u_k1, u_k2, u_k3)));\n}\n";
  t.uniforms = {{"u_k0", curve.k[0]}, {"u_k1", curve.k[1]}, {"u_k2", curve.k[2]}, {"u_k3", curve.k[3]}};
  t.encode_srgb = false;  // daylight_display_encode already clamps and encodes
  return t;
}

ToneShader false_colour_shader(const render::FalseColourSpec& spec) {
  const render::FalseColourGpu g = render::false_colour_gpu(spec);
  ToneShader t;
  t.source = std::string(render::tone_glsl_source());
  t.source += "uniform float u_lo, u_hi;\nvec3 tone_map(vec3 rgb, float y) {\n  return daylight_false_colour(y, ivec3(" +
              std::to_string(g.mode[0]) + ", " + std::to_string(g.mode[1]) + ", " + std::to_string(g.mode[2]) +
              "), vec2(u_lo, u_hi));\n}\n";
  t.uniforms = {{"u_lo", g.range[0]}, {"u_hi", g.range[1]}};
  t.encode_srgb = false;  // daylight_false_colour returns sRGB-encoded colours
  return t;
}

// ---- Renderer -----------------------------------------------------------------------------------------
Renderer::Renderer(Context& context, int width, int height) : m_context(context), m_gl(context.gl()) {
  dl::require_in_range("width", width, 1, 16384, "px");
  dl::require_in_range("height", height, 1, 16384, "px");
  m_width = width;
  m_height = height;
  const Functions& gl = m_gl;
  m_scene_program = compile_program(gl, scene_vertex_source(), scene_fragment_source());
  m_shadow_program = compile_program(gl, position_vertex_source("u_light_view_proj"), kShadowFragment);
  m_sky_program = compile_program(gl, sky_vertex_source(), sky_fragment_source());
  m_offset_clamp = gl.polygon_offset_clamp();
  gl.CreateVertexArrays(1, &m_vao);
  gl.CreateBuffers(1, &m_dummy_buffer);
  const float zeros[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  gl.NamedBufferStorage(m_dummy_buffer, sizeof zeros, zeros, 0);
  gl.CreateBuffers(1, &m_frame_ubo);
  gl.NamedBufferStorage(m_frame_ubo, sizeof(FrameBlock), nullptr, GL_DYNAMIC_STORAGE_BIT);
  gl.CreateBuffers(1, &m_buffers[kSkySh]);
  gl.NamedBufferStorage(m_buffers[kSkySh], sizeof(float) * dl::sh::kMaxBands * dl::sh::kMaxBands, nullptr,
                        GL_DYNAMIC_STORAGE_BIT);
  gl.CreateQueries(GL_TIMESTAMP, 2, m_queries.data());
  gl.CreateSamplers(1, &m_shadow_raw_sampler);
  gl.SamplerParameteri(m_shadow_raw_sampler, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.SamplerParameteri(m_shadow_raw_sampler, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.SamplerParameteri(m_shadow_raw_sampler, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.SamplerParameteri(m_shadow_raw_sampler, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.SamplerParameteri(m_shadow_raw_sampler, GL_TEXTURE_COMPARE_MODE, GL_NONE);
  create_targets();
  check_gl(gl, "Renderer()");
}

Renderer::~Renderer() {
  const Functions& gl = m_gl;
  gl.DeleteProgram(m_scene_program);
  gl.DeleteProgram(m_shadow_program);
  gl.DeleteProgram(m_sky_program);
  if (m_pane_program) gl.DeleteProgram(m_pane_program);
  if (m_pane_sun_program) gl.DeleteProgram(m_pane_sun_program);
  for (const auto& [source, program] : m_tone_programs) gl.DeleteProgram(program);
  gl.DeleteVertexArrays(1, &m_vao);
  for (unsigned b : m_buffers)
    if (b) gl.DeleteBuffers(1, &b);
  if (m_index_buffer) gl.DeleteBuffers(1, &m_index_buffer);
  gl.DeleteBuffers(1, &m_dummy_buffer);
  gl.DeleteBuffers(1, &m_frame_ubo);
  gl.DeleteQueries(2, m_queries.data());
  gl.DeleteSamplers(1, &m_shadow_raw_sampler);
  const unsigned fbos[4] = {m_hdr_fbo, m_ldr_fbo, m_shadow_fbo, m_sun_tau_fbo};
  for (unsigned f : fbos)
    if (f) gl.DeleteFramebuffers(1, &f);
  const unsigned textures[6] = {m_hdr_color, m_hdr_depth, m_ldr_color, m_shadow_depth, m_sun_tau, m_screen_sun};
  for (unsigned t : textures)
    if (t) gl.DeleteTextures(1, &t);
}

void Renderer::set_screen_sun_visibility(const render::ImageF& visibility) {
  if (visibility.width() != m_width || visibility.height() != m_height)
    throw dl::InvalidArgument("screen sun visibility is " + std::to_string(visibility.width()) + " x " +
                              std::to_string(visibility.height()) + " px, the renderer " + std::to_string(m_width) +
                              " x " + std::to_string(m_height));
  std::vector<float> rows(static_cast<std::size_t>(m_width) * static_cast<std::size_t>(m_height));
  for (int y = 0; y < m_height; ++y)  // GL's row 0 is the bottom one
    for (int x = 0; x < m_width; ++x) {
      const float v = visibility.at(x, m_height - 1 - y);
      if (!(v >= 0.0f && v <= 1.0f))
        throw dl::InvalidArgument("screen sun visibility " + std::to_string(v) + " at pixel " + std::to_string(x) + "," +
                                  std::to_string(m_height - 1 - y) + " is outside [0, 1]");
      rows[static_cast<std::size_t>(y) * static_cast<std::size_t>(m_width) + static_cast<std::size_t>(x)] = v;
    }
  const Functions& gl = m_gl;
  if (m_screen_sun == 0) {
    gl.CreateTextures(GL_TEXTURE_2D, 1, &m_screen_sun);
    gl.TextureStorage2D(m_screen_sun, 1, GL_R32F, m_width, m_height);
    gl.TextureParameteri(m_screen_sun, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TextureParameteri(m_screen_sun, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  gl.TextureSubImage2D(m_screen_sun, 0, 0, 0, m_width, m_height, GL_RED, GL_FLOAT, rows.data());
}

void Renderer::create_targets() {
  const Functions& gl = m_gl;
  if (m_hdr_fbo) {
    gl.DeleteFramebuffers(1, &m_hdr_fbo);
    gl.DeleteFramebuffers(1, &m_ldr_fbo);
    const unsigned textures[3] = {m_hdr_color, m_hdr_depth, m_ldr_color};
    gl.DeleteTextures(3, textures);
  }
  gl.CreateTextures(GL_TEXTURE_2D, 1, &m_hdr_color);
  gl.TextureStorage2D(m_hdr_color, 1, GL_RGBA32F, m_width, m_height);
  gl.TextureParameteri(m_hdr_color, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TextureParameteri(m_hdr_color, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.CreateTextures(GL_TEXTURE_2D, 1, &m_hdr_depth);
  gl.TextureStorage2D(m_hdr_depth, 1, GL_DEPTH_COMPONENT32F, m_width, m_height);
  gl.CreateFramebuffers(1, &m_hdr_fbo);
  gl.NamedFramebufferTexture(m_hdr_fbo, GL_COLOR_ATTACHMENT0, m_hdr_color, 0);
  gl.NamedFramebufferTexture(m_hdr_fbo, GL_DEPTH_ATTACHMENT, m_hdr_depth, 0);
  gl.NamedFramebufferDrawBuffer(m_hdr_fbo, GL_COLOR_ATTACHMENT0);
  gl.NamedFramebufferReadBuffer(m_hdr_fbo, GL_COLOR_ATTACHMENT0);
  if (gl.CheckNamedFramebufferStatus(m_hdr_fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw ContextError("HDR framebuffer (RGBA32F + depth 32F) is incomplete");
  gl.CreateTextures(GL_TEXTURE_2D, 1, &m_ldr_color);
  gl.TextureStorage2D(m_ldr_color, 1, GL_RGBA8, m_width, m_height);
  gl.CreateFramebuffers(1, &m_ldr_fbo);
  gl.NamedFramebufferTexture(m_ldr_fbo, GL_COLOR_ATTACHMENT0, m_ldr_color, 0);
  gl.NamedFramebufferDrawBuffer(m_ldr_fbo, GL_COLOR_ATTACHMENT0);
  if (gl.CheckNamedFramebufferStatus(m_ldr_fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw ContextError("display framebuffer (RGBA8) is incomplete");
}

void Renderer::resize(int width, int height) {
  dl::require_in_range("width", width, 1, 16384, "px");
  dl::require_in_range("height", height, 1, 16384, "px");
  if (width == m_width && height == m_height) return;
  m_width = width;
  m_height = height;
  if (m_screen_sun) {  // per pixel of the old size: SunShadow::Screen needs a new one
    m_gl.DeleteTextures(1, &m_screen_sun);
    m_screen_sun = 0;
  }
  create_targets();
}

void Renderer::set_scene(const SceneBuffers& scene) {
  dl::require_in_range("transfer bands", scene.bands, 1, dl::sh::kMaxBands);
  if (scene.positions.size() % 3 != 0 || scene.positions.empty())
    throw dl::InvalidArgument("scene positions: " + std::to_string(scene.positions.size()) +
                              " floats, expected 3 per vertex and at least one vertex");
  const std::size_t nv = scene.positions.size() / 3;
  const std::size_t k = static_cast<std::size_t>(scene.bands) * static_cast<std::size_t>(scene.bands);
  auto require_size = [nv](const char* name, std::size_t got, std::size_t per_vertex) {
    if (got != nv * per_vertex)
      throw dl::InvalidArgument(std::string("scene ") + name + ": " + std::to_string(got) + " floats, expected " +
                                std::to_string(per_vertex) + " per vertex × " + std::to_string(nv) + " vertices");
  };
  require_size("normals", scene.normals.size(), 3);
  if (scene.reflectance.size() != nv && scene.reflectance.size() != 3 * nv)
    throw dl::InvalidArgument("scene reflectance: " + std::to_string(scene.reflectance.size()) +
                              " floats, expected 1 or 3 per vertex × " + std::to_string(nv) + " vertices");
  require_size("transfer", scene.transfer.size(), k);
  if (!scene.ground_transfer.empty()) require_size("ground transfer", scene.ground_transfer.size(), 1);
  if (!scene.sun_visibility.empty()) require_size("sun visibility", scene.sun_visibility.size(), 1);
  if (!scene.sun_bounce.empty()) require_size("sun bounce", scene.sun_bounce.size(), 1);
  if (!scene.back_transfer.empty()) require_size("back transfer", scene.back_transfer.size(), k);
  if (!scene.back_ground_transfer.empty()) require_size("back ground transfer", scene.back_ground_transfer.size(), 1);
  if (!scene.back_sun_visibility.empty()) require_size("back sun visibility", scene.back_sun_visibility.size(), 1);
  if (!scene.back_sun_bounce.empty()) require_size("back sun bounce", scene.back_sun_bounce.size(), 1);
  if (scene.indices.size() % 3 != 0)
    throw dl::InvalidArgument("scene indices: " + std::to_string(scene.indices.size()) + " is not 3 per triangle");
  for (std::uint32_t i : scene.indices)
    if (i >= nv)
      throw dl::InvalidArgument("scene index " + std::to_string(i) + " is out of range [0, " +
                                std::to_string(nv - 1) + "]");
  const std::size_t triangles = scene.indices.size() / 3;
  if (!scene.triangle_pane.empty() && scene.triangle_pane.size() != triangles)
    throw dl::InvalidArgument("scene triangle panes: " + std::to_string(scene.triangle_pane.size()) +
                              " values, expected none or 1 per triangle × " + std::to_string(triangles));
  for (std::int32_t p : scene.triangle_pane)
    if (p < -1 || p >= static_cast<std::int64_t>(scene.panes.size()))
      throw dl::InvalidArgument("scene triangle pane " + std::to_string(p) + " is out of range [-1, " +
                                std::to_string(static_cast<long long>(scene.panes.size()) - 1) + "]");
  for (const dl::Glazing& pane : scene.panes) pane.validate();
  GLint max_ssbo = 0;
  m_gl.GetIntegerv(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &max_ssbo);
  const double transfer_bytes = static_cast<double>(scene.transfer.size()) * sizeof(float);
  if (transfer_bytes > static_cast<double>(max_ssbo))
    throw dl::InvalidArgument("scene transfer: " + std::to_string(static_cast<long long>(transfer_bytes)) +
                              " bytes exceed this GL's shader storage block limit of " + std::to_string(max_ssbo) +
                              " bytes (use fewer bands or vertices)");

  // Index buffer: the opaque triangles first, then the panes (drawn by their own passes); the panes'
  // table index in that order (gl_PrimitiveID of the pane draw).
  std::vector<std::uint32_t> ordered;
  std::vector<std::int32_t> pane_of_triangle;
  std::vector<float> optics;
  std::span<const std::uint32_t> indices = scene.indices;
  const bool any_pane =
      std::any_of(scene.triangle_pane.begin(), scene.triangle_pane.end(), [](std::int32_t p) { return p >= 0; });
  if (any_pane) {
    ordered.reserve(scene.indices.size());
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t t = 0; t < triangles; ++t) {
        const std::int32_t p = scene.triangle_pane[t];
        if ((p >= 0) != (pass == 1)) continue;
        ordered.insert(ordered.end(), scene.indices.begin() + static_cast<std::ptrdiff_t>(3 * t),
                       scene.indices.begin() + static_cast<std::ptrdiff_t>(3 * t + 3));
        if (pass == 1) pane_of_triangle.push_back(p);
      }
    indices = ordered;
    for (const dl::Glazing& pane : scene.panes) {
      const std::vector<float> table = pane_optics_table(pane);
      optics.insert(optics.end(), table.begin(), table.end());
    }
  }

  const Functions& gl = m_gl;
  auto upload = [&gl](unsigned& buffer, const void* data, std::size_t bytes) {
    if (buffer) gl.DeleteBuffers(1, &buffer);
    buffer = 0;
    if (bytes == 0) return;
    gl.CreateBuffers(1, &buffer);
    gl.NamedBufferStorage(buffer, static_cast<GLsizeiptr>(bytes), data, GL_DYNAMIC_STORAGE_BIT);
  };
  auto upload_floats = [&](Binding b, std::span<const float> values) { upload(m_buffers[b], values.data(), values.size_bytes()); };
  upload_floats(kPositions, scene.positions);
  upload_floats(kNormals, scene.normals);
  upload_floats(kReflectance, scene.reflectance);
  upload_floats(kTransfer, scene.transfer);
  upload_floats(kGround, scene.ground_transfer);
  upload_floats(kVisibility, scene.sun_visibility);
  upload_floats(kBounce, scene.sun_bounce);
  upload_floats(kBackTransfer, scene.back_transfer);
  upload_floats(kBackGround, scene.back_ground_transfer);
  upload_floats(kBackVisibility, scene.back_sun_visibility);
  upload_floats(kBackBounce, scene.back_sun_bounce);
  upload_floats(kPaneOptics, optics);
  upload(m_buffers[kTrianglePane], pane_of_triangle.data(), pane_of_triangle.size() * sizeof(std::int32_t));
  upload(m_index_buffer, indices.data(), indices.size_bytes());
  gl.VertexArrayElementBuffer(m_vao, m_index_buffer);
  if (any_pane && !m_pane_program) {  // compiled for the first glazed scene only
    m_pane_program = compile_program(gl, position_vertex_source("u_view_proj"), pane_fragment_source());
    m_pane_sun_program = compile_program(gl, position_vertex_source("u_light_view_proj"), pane_sun_fragment_source());
  }
  m_bands = scene.bands;
  m_vertex_count = nv;
  m_index_count = scene.indices.size();
  m_pane_index_count = 3 * pane_of_triangle.size();
  m_reflectance_components = scene.reflectance.size() == 3 * nv ? 3 : 1;
  m_has_ground = !scene.ground_transfer.empty();
  m_has_visibility = !scene.sun_visibility.empty();
  m_has_bounce = !scene.sun_bounce.empty();
  m_has_back_transfer = !scene.back_transfer.empty();
  m_has_back_ground = !scene.back_ground_transfer.empty();
  m_has_back_visibility = !scene.back_sun_visibility.empty();
  m_has_back_bounce = !scene.back_sun_bounce.empty();
  m_bounds = bounds_of(scene.positions);
  m_shadow_dirty = true;
  check_gl(gl, "set_scene");
}

void Renderer::update_vertex_array(const char* name, unsigned binding, std::span<const float> values, bool& has) {
  if (values.size() != m_vertex_count)
    throw dl::InvalidArgument(std::string(name) + ": " + std::to_string(values.size()) + " values, expected " +
                              std::to_string(m_vertex_count));
  unsigned& buffer = m_buffers[binding];
  if (!has) {
    if (buffer) m_gl.DeleteBuffers(1, &buffer);
    m_gl.CreateBuffers(1, &buffer);
    m_gl.NamedBufferStorage(buffer, static_cast<GLsizeiptr>(values.size_bytes()), values.data(), GL_DYNAMIC_STORAGE_BIT);
    has = true;
  } else {
    m_gl.NamedBufferSubData(buffer, 0, static_cast<GLsizeiptr>(values.size_bytes()), values.data());
  }
}

void Renderer::update_sun_visibility(std::span<const float> visibility, std::span<const float> back) {
  update_vertex_array("sun visibility", kVisibility, visibility, m_has_visibility);
  if (!back.empty()) update_vertex_array("back sun visibility", kBackVisibility, back, m_has_back_visibility);
}

void Renderer::update_sun_bounce(std::span<const float> bounce, std::span<const float> back) {
  update_vertex_array("sun bounce", kBounce, bounce, m_has_bounce);
  if (!back.empty()) update_vertex_array("back sun bounce", kBackBounce, back, m_has_back_bounce);
}

void Renderer::set_lighting(const Lighting& lighting) {
  const std::size_t k = static_cast<std::size_t>(m_bands) * static_cast<std::size_t>(m_bands);
  if (m_bands == 0) throw dl::InvalidArgument("set_lighting before set_scene");
  if (lighting.sky_coefficients.size() < k)
    throw dl::InvalidArgument("sky coefficients: " + std::to_string(lighting.sky_coefficients.size()) +
                              " values, expected at least bands² = " + std::to_string(k));
  dl::require_in_range("ground luminance", lighting.ground_luminance_cd_m2, 0.0, 1e12, "cd/m2");
  dl::require_in_range("sun normal illuminance", lighting.sun_normal_illuminance_lx, 0.0, 1e7, "lx");
  dl::require_in_range("sun angular radius", lighting.sun_angular_radius_rad, 1e-6, 0.1, "rad");
  const Vec3 s = lighting.sun_direction;
  if (!(glm::length(s) > 0.0) || !std::isfinite(glm::length(s)))
    throw dl::InvalidArgument("sun direction must be a finite non-zero vector");
  const Vec3 previous_sun = m_lighting.sun_direction;
  m_lighting = lighting;
  m_lighting.sun_direction = glm::normalize(s);
  if (glm::length(m_lighting.sun_direction - previous_sun) > 0.0) m_shadow_dirty = true;
  float coefficients[dl::sh::kMaxBands * dl::sh::kMaxBands];
  for (std::size_t i = 0; i < k; ++i) coefficients[i] = static_cast<float>(lighting.sky_coefficients[i]);
  m_gl.NamedBufferSubData(m_buffers[kSkySh], 0, static_cast<GLsizeiptr>(k * sizeof(float)), coefficients);
}

void Renderer::set_settings(const RenderSettings& settings) {
  dl::require_in_range("shadow map size", settings.shadow_map_size, 64, 8192, "texels");
  dl::require_in_range("PCF radius", settings.pcf_radius, 0, 4, "texels");
  dl::require_in_range("maximum penumbra radius", settings.penumbra_max_radius_texels, 1, 64, "texels");
  dl::require_in_range("shadow bias clamp", static_cast<double>(settings.max_bias_texels), 0.1, 1000.0, "texels");
  if (settings.shadow_map_size != m_settings.shadow_map_size || settings.slope_bias != m_settings.slope_bias ||
      settings.constant_bias != m_settings.constant_bias || settings.max_bias_texels != m_settings.max_bias_texels)
    m_shadow_dirty = true;
  m_settings = settings;
}

void Renderer::render_shadow_map() {
  const Functions& gl = m_gl;
  const int size = m_settings.shadow_map_size;
  if (m_shadow_size != size) {
    if (m_shadow_fbo) {
      gl.DeleteFramebuffers(1, &m_shadow_fbo);
      gl.DeleteTextures(1, &m_shadow_depth);
    }
    m_shadow_depth = create_light_texture(gl, GL_DEPTH_COMPONENT32F, size);
    gl.TextureParameteri(m_shadow_depth, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    gl.TextureParameteri(m_shadow_depth, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    gl.CreateFramebuffers(1, &m_shadow_fbo);
    gl.NamedFramebufferTexture(m_shadow_fbo, GL_DEPTH_ATTACHMENT, m_shadow_depth, 0);
    gl.NamedFramebufferDrawBuffer(m_shadow_fbo, GL_NONE);
    gl.NamedFramebufferReadBuffer(m_shadow_fbo, GL_NONE);
    if (gl.CheckNamedFramebufferStatus(m_shadow_fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw ContextError("shadow-map framebuffer is incomplete");
    m_shadow_size = size;
  }
  // Orthographic light frustum fitted to the scene's bounding sphere (centre c, radius R), looking along −s.
  const Vec3 s = m_lighting.sun_direction;
  const Vec3 c = m_bounds.center();
  const double r = std::max(m_bounds.radius(), 1e-3) * 1.01;
  const Vec3 up = std::abs(s.z) < 0.99 ? Vec3{0.0, 0.0, 1.0} : Vec3{0.0, 1.0, 0.0};
  const glm::dmat4 view = glm::lookAt(c + s * (2.0 * r), c, up);
  const glm::dmat4 proj = glm::ortho(-r, r, -r, r, r, 3.0 * r);
  to_floats(proj * view, m_light_view_proj.data());
  m_shadow_texel_m = 2.0 * r / size;
  m_shadow_depth_range_m = 2.0 * r;

  // The frame block must carry the light matrix (and, for the panes, the sun) for the shadow passes.
  m_gl.NamedBufferSubData(m_frame_ubo, offsetof(FrameBlock, light_view_proj), sizeof(float) * 16,
                          m_light_view_proj.data());
  const float sun[4] = {static_cast<float>(s.x), static_cast<float>(s.y), static_cast<float>(s.z),
                        static_cast<float>(m_lighting.sun_normal_illuminance_lx)};
  m_gl.NamedBufferSubData(m_frame_ubo, offsetof(FrameBlock, sun), sizeof sun, sun);
  gl.BindFramebuffer(GL_FRAMEBUFFER, m_shadow_fbo);
  gl.Viewport(0, 0, size, size);
  gl.ClearDepthf(1.0f);
  gl.Clear(GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.DepthMask(GL_TRUE);
  gl.Disable(GL_CULL_FACE);
  gl.Enable(GL_POLYGON_OFFSET_FILL);
  if (m_offset_clamp)  // clamp in window depth: depth 0…1 spans m_shadow_depth_range_m
    m_offset_clamp(m_settings.slope_bias, m_settings.constant_bias,
                          static_cast<float>(static_cast<double>(m_settings.max_bias_texels) * m_shadow_texel_m /
                                             m_shadow_depth_range_m));
  else
    gl.PolygonOffset(m_settings.slope_bias, m_settings.constant_bias);
  gl.UseProgram(m_shadow_program);
  gl.BindVertexArray(m_vao);
  const std::size_t opaque_count = m_index_count - m_pane_index_count;
  if (opaque_count > 0) gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(opaque_count), GL_UNSIGNED_INT, nullptr);
  gl.Disable(GL_POLYGON_OFFSET_FILL);
  if (m_pane_index_count > 0) render_sun_transmittance(size);
  m_shadow_sun = s;
  m_shadow_dirty = false;
}

// The sun-transmittance map (same texels as the shadow map): cleared to 1, each pane fragment nearer the sun
// than the shadow map's first opaque surface multiplies its texel by τ(θ_sun) (GL_ZERO, GL_SRC_COLOR). So a
// receiver that the shadow map finds lit (it is that first surface) reads the product of the τ of the panes
// between it and the sun — several panes multiply, in any order. Limits: one value per texel (pane edges
// are resolved to the shadow map's texels, bilinear between them); a receiver in the PCF penumbra reads τ at
// the kernel's centre.
void Renderer::render_sun_transmittance(int size) {
  const Functions& gl = m_gl;
  if (m_sun_tau_size != size) {
    if (m_sun_tau_fbo) {
      gl.DeleteFramebuffers(1, &m_sun_tau_fbo);
      gl.DeleteTextures(1, &m_sun_tau);
    }
    m_sun_tau = create_light_texture(gl, GL_R32F, size);
    gl.CreateFramebuffers(1, &m_sun_tau_fbo);
    gl.NamedFramebufferTexture(m_sun_tau_fbo, GL_COLOR_ATTACHMENT0, m_sun_tau, 0);
    gl.NamedFramebufferTexture(m_sun_tau_fbo, GL_DEPTH_ATTACHMENT, m_shadow_depth, 0);
    gl.NamedFramebufferDrawBuffer(m_sun_tau_fbo, GL_COLOR_ATTACHMENT0);
    if (gl.CheckNamedFramebufferStatus(m_sun_tau_fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw ContextError("sun-transmittance framebuffer (R32F + the shadow map's depth) is incomplete");
    m_sun_tau_size = size;
  }
  const float one[4] = {1.0f, 1.0f, 1.0f, 1.0f};
  gl.ClearNamedFramebufferfv(m_sun_tau_fbo, GL_COLOR, 0, one);
  gl.BindFramebuffer(GL_FRAMEBUFFER, m_sun_tau_fbo);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.DepthMask(GL_FALSE);
  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_ZERO, GL_SRC_COLOR);
  gl.UseProgram(m_pane_sun_program);
  draw_panes();
  gl.Disable(GL_BLEND);
  gl.DepthMask(GL_TRUE);
}

void Renderer::draw_panes() {
  const std::size_t opaque_count = m_index_count - m_pane_index_count;
  m_gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(m_pane_index_count), GL_UNSIGNED_INT,
                    reinterpret_cast<const void*>(opaque_count * sizeof(std::uint32_t)));
}

FrameTimes Renderer::render(const Camera& camera) {
  if (m_vertex_count == 0) throw dl::InvalidArgument("render before set_scene");
  const auto t0 = std::chrono::steady_clock::now();
  const Functions& gl = m_gl;
  FrameTimes times;
  if (m_query_pending) {  // previous frame's timer, without waiting for it
    GLuint64 available = 0;
    gl.GetQueryObjectui64v(m_queries[1], GL_QUERY_RESULT_AVAILABLE, &available);
    if (available) {
      GLuint64 start_ns = 0, end_ns = 0;
      gl.GetQueryObjectui64v(m_queries[0], GL_QUERY_RESULT, &start_ns);
      gl.GetQueryObjectui64v(m_queries[1], GL_QUERY_RESULT, &end_ns);
      m_last_gpu_ms = static_cast<double>(end_ns - start_ns) * 1e-6;
    }
    m_query_pending = false;
  }
  gl.QueryCounter(m_queries[0], GL_TIMESTAMP);

  const std::size_t k = static_cast<std::size_t>(m_bands) * static_cast<std::size_t>(m_bands);
  for (GLuint b = 0; b < kBindingCount; ++b)
    gl.BindBufferBase(GL_SHADER_STORAGE_BUFFER, b, m_buffers[b] ? m_buffers[b] : m_dummy_buffer);
  gl.BindBufferBase(GL_UNIFORM_BUFFER, 0, m_frame_ubo);

  const bool sun_on = m_lighting.sun_normal_illuminance_lx > 0.0;
  const bool shadow_map = m_settings.sun_shadow == SunShadow::ShadowMap && m_settings.sun_term && sun_on;
  if (shadow_map && (m_shadow_dirty || m_shadow_sun != m_lighting.sun_direction)) {
    render_shadow_map();
    times.shadow_map_updated = true;
  }

  const CameraMatrices cm = camera_matrices(camera, m_bounds, static_cast<double>(m_width) / m_height);
  FrameBlock f{};
  to_floats(cm.view_proj, f.view_proj);
  to_floats(cm.inv_view_proj, f.inv_view_proj);
  std::memcpy(f.light_view_proj, m_light_view_proj.data(), sizeof f.light_view_proj);
  f.camera_pos[0] = static_cast<float>(camera.position.x);
  f.camera_pos[1] = static_cast<float>(camera.position.y);
  f.camera_pos[2] = static_cast<float>(camera.position.z);
  f.camera_pos[3] = 1.0f;
  const Vec3 s = m_lighting.sun_direction;
  f.sun[0] = static_cast<float>(s.x);
  f.sun[1] = static_cast<float>(s.y);
  f.sun[2] = static_cast<float>(s.z);
  f.sun[3] = static_cast<float>(m_lighting.sun_normal_illuminance_lx);
  const double r_sun = m_lighting.sun_angular_radius_rad;
  const double disc_sr = dl::kTwoPi * (1.0 - std::cos(r_sun));
  f.light[0] = static_cast<float>(m_lighting.ground_luminance_cd_m2);
  f.light[1] = static_cast<float>(std::cos(r_sun));
  f.light[2] = static_cast<float>(m_lighting.sun_normal_illuminance_lx / disc_sr);
  f.light[3] = static_cast<float>(static_cast<double>(m_settings.normal_offset_texels) * m_shadow_texel_m);
  int shadow_mode = 0;
  if (m_settings.sun_shadow == SunShadow::ShadowMap) shadow_mode = 1;
  if (m_settings.sun_shadow == SunShadow::PerVertex && m_has_visibility) shadow_mode = 2;
  if (m_settings.sun_shadow == SunShadow::Screen) {
    if (m_screen_sun == 0) throw dl::InvalidArgument("SunShadow::Screen without set_screen_sun_visibility");
    shadow_mode = 3;
  }
  int bits = 0;
  if (m_has_ground) bits |= kFlagGround;
  if (m_has_bounce && m_settings.sun_bounce) bits |= kFlagBounce;
  if (m_settings.sky_term) bits |= kFlagSkyTerm;
  if (m_settings.sun_term) bits |= kFlagSunTerm;
  if (m_settings.draw_sky) bits |= kFlagDrawSky;
  if (m_settings.sun_disc) bits |= kFlagSunDisc;
  if (m_has_back_transfer) bits |= kFlagBackTransfer;
  if (m_has_back_ground) bits |= kFlagBackGround;
  if (m_has_back_visibility) bits |= kFlagBackVisibility;
  if (m_has_back_bounce) bits |= kFlagBackBounce;
  if (m_pane_index_count > 0 && shadow_mode == 1 && m_sun_tau_size > 0) bits |= kFlagSunTau;
  if (m_settings.sun_penumbra == SunPenumbra::Physical) bits |= kFlagPhysicalPenumbra;
  if (m_pane_index_count > 0 && m_settings.pane_reflection && m_settings.draw_sky) bits |= kFlagPaneReflection;
  f.flags[0] = static_cast<std::int32_t>(k);
  f.flags[1] = m_reflectance_components;
  f.flags[2] = shadow_mode;
  f.flags[3] = bits;
  const SkyShaderParams& sky = m_lighting.sky;
  const double n = sky.formula == SkyFormula::MoonSpencer ? 1.0 : sky.normalisation;
  f.sky_grad[0] = static_cast<float>(sky.a);
  f.sky_grad[1] = static_cast<float>(sky.b);
  f.sky_grad[2] = static_cast<float>(n * sky.zenith_luminance_cd_m2);
  f.sky_grad[3] = static_cast<float>(static_cast<int>(sky.formula));
  f.sky_ind[0] = static_cast<float>(sky.f0);
  f.sky_ind[1] = static_cast<float>(sky.c);
  f.sky_ind[2] = static_cast<float>(sky.d);
  f.sky_ind[3] = static_cast<float>(sky.e);
  const Vec3 sky_sun = glm::length(sky.sun_direction) > 0.0 ? glm::normalize(sky.sun_direction) : Vec3{0, 0, 1};
  f.sky_sun[0] = static_cast<float>(sky_sun.x);
  f.sky_sun[1] = static_cast<float>(sky_sun.y);
  f.sky_sun[2] = static_cast<float>(sky_sun.z);
  f.sky_sun[3] = static_cast<float>(sky.ground_luminance_cd_m2);
  f.misc[0] = static_cast<float>(m_settings.pcf_radius);
  f.misc[1] = m_shadow_size > 0 ? 1.0f / static_cast<float>(m_shadow_size) : 0.0f;
  // Penumbra radius (texels) per unit of map depth: Δd_m · tan r / texel_m with Δd_m = Δz · D_m.
  f.misc[2] = m_shadow_texel_m > 0.0
                  ? static_cast<float>(m_shadow_depth_range_m * std::tan(r_sun) / m_shadow_texel_m)
                  : 0.0f;
  // The shader clamps to [max(pcf_radius, ½), maximum]: keep the maximum ≥ the minimum (GLSL clamp is
  // undefined otherwise).
  f.misc[3] = static_cast<float>(std::max(m_settings.penumbra_max_radius_texels, m_settings.pcf_radius));
  gl.NamedBufferSubData(m_frame_ubo, 0, sizeof f, &f);

  gl.BindFramebuffer(GL_FRAMEBUFFER, m_hdr_fbo);
  gl.Viewport(0, 0, m_width, m_height);
  const float black[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  gl.ClearNamedFramebufferfv(m_hdr_fbo, GL_COLOR, 0, black);
  const float one = 1.0f;
  gl.ClearNamedFramebufferfv(m_hdr_fbo, GL_DEPTH, 0, &one);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthMask(GL_TRUE);
  gl.DepthFunc(GL_LESS);
  gl.Disable(GL_CULL_FACE);
  gl.UseProgram(m_scene_program);
  gl.BindTextureUnit(0, m_shadow_depth);
  gl.BindTextureUnit(2, m_shadow_depth);
  gl.BindSampler(2, m_shadow_raw_sampler);
  if (bits & kFlagSunTau) gl.BindTextureUnit(1, m_sun_tau);
  if (m_screen_sun) gl.BindTextureUnit(3, m_screen_sun);
  gl.BindVertexArray(m_vao);
  const std::size_t opaque_count = m_index_count - m_pane_index_count;
  if (opaque_count > 0) gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(opaque_count), GL_UNSIGNED_INT, nullptr);
  gl.BindSampler(2, 0);  // unit 2 back to the texture's own parameters for other programs
  // Sky behind everything: a full-screen triangle at depth 1 where nothing was drawn.
  gl.DepthFunc(GL_LEQUAL);
  gl.DepthMask(GL_FALSE);
  gl.UseProgram(m_sky_program);
  gl.DrawArrays(GL_TRIANGLES, 0, 3);
  // Panes over opaque surfaces and sky: in front of the opaque depth, not writing it; dst = add + τ·dst.
  if (m_pane_index_count > 0) {
    gl.DepthFunc(GL_LESS);
    gl.Enable(GL_BLEND);
    gl.BlendFunc(GL_ONE, GL_SRC1_COLOR);
    gl.UseProgram(m_pane_program);
    draw_panes();
    gl.Disable(GL_BLEND);
  }
  gl.DepthMask(GL_TRUE);
  gl.DepthFunc(GL_LESS);
  gl.QueryCounter(m_queries[1], GL_TIMESTAMP);
  m_query_pending = true;
  const auto t1 = std::chrono::steady_clock::now();
  times.cpu_submit_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  times.gpu_ms = m_last_gpu_ms;
  check_gl(gl, "render");
  return times;
}

void Renderer::tone_map(const ToneShader& tone, bool to_display_target, unsigned target_framebuffer) {
  const Functions& gl = m_gl;
  const std::string fragment = tone_fragment_source(tone.source, tone.encode_srgb);
  auto it = m_tone_programs.find(fragment);
  if (it == m_tone_programs.end())
    it = m_tone_programs.emplace(fragment, compile_program(gl, sky_vertex_source(), fragment)).first;
  const unsigned program = it->second;
  gl.BindFramebuffer(GL_FRAMEBUFFER, to_display_target ? m_ldr_fbo : target_framebuffer);
  gl.Viewport(0, 0, m_width, m_height);
  gl.Disable(GL_DEPTH_TEST);
  gl.UseProgram(program);
  for (const auto& [name, value] : tone.uniforms) {
    const GLint loc = gl.GetUniformLocation(program, name.c_str());
    if (loc >= 0) gl.Uniform1f(loc, value);
  }
  gl.BindTextureUnit(0, m_hdr_color);
  gl.BindVertexArray(m_vao);
  gl.DrawArrays(GL_TRIANGLES, 0, 3);
  gl.Enable(GL_DEPTH_TEST);
  check_gl(gl, "tone_map");
}

ImageF Renderer::read_luminance() {
  std::vector<float> rgba(static_cast<std::size_t>(m_width) * m_height * 4);
  m_gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  m_gl.GetTextureImage(m_hdr_color, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(rgba.size() * sizeof(float)),
                       rgba.data());
  ImageF out(m_width, m_height);
  for (int y = 0; y < m_height; ++y)
    for (int x = 0; x < m_width; ++x)
      out.at(x, m_height - 1 - y) = rgba[(static_cast<std::size_t>(y) * m_width + x) * 4 + 3];
  check_gl(m_gl, "read_luminance");
  return out;
}

ImageRgbF Renderer::read_rgb() {
  std::vector<float> rgba(static_cast<std::size_t>(m_width) * m_height * 4);
  m_gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  m_gl.GetTextureImage(m_hdr_color, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(rgba.size() * sizeof(float)),
                       rgba.data());
  ImageRgbF out(m_width, m_height);
  for (int y = 0; y < m_height; ++y)
    for (int x = 0; x < m_width; ++x) {
      const float* p = &rgba[(static_cast<std::size_t>(y) * m_width + x) * 4];
      out.at(x, m_height - 1 - y) = Rgb{p[0], p[1], p[2]};
    }
  check_gl(m_gl, "read_rgb");
  return out;
}

Image8 Renderer::read_display() {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(m_width) * m_height * 4);
  m_gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  m_gl.GetTextureImage(m_ldr_color, 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(rgba.size()), rgba.data());
  Image8 out(m_width, m_height);
  for (int y = 0; y < m_height; ++y)
    for (int x = 0; x < m_width; ++x) {
      const std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * m_width + x) * 4];
      out.at(x, m_height - 1 - y) = Rgb8{p[0], p[1], p[2]};
    }
  check_gl(m_gl, "read_display");
  return out;
}

Vec3 Renderer::pixel_direction(const Camera& camera, double x, double y) const {
  const CameraMatrices cm = camera_matrices(camera, m_bounds, static_cast<double>(m_width) / m_height);
  const double ndc_x = 2.0 * (x + 0.5) / m_width - 1.0;
  const double ndc_y = 1.0 - 2.0 * (y + 0.5) / m_height;
  const glm::dvec4 a = cm.inv_view_proj * glm::dvec4(ndc_x, ndc_y, -1.0, 1.0);
  const glm::dvec4 b = cm.inv_view_proj * glm::dvec4(ndc_x, ndc_y, 1.0, 1.0);
  return glm::normalize(Vec3(b) / b.w - Vec3(a) / a.w);
}

}  // namespace render::gl
