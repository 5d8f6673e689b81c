#pragma once
// OpenGL 4.5 core renderer of per-vertex precomputed radiance transfer (PRT) in absolute units.
//
// Per vertex v (DESIGN.md §4; T_i = (1/π)∫ Y_i H V max(n·ω,0) dω, T_g likewise over the ground):
//   sky + ground   L_sky(v) = ρ_v (Σ_i L_i T_vi + L_g T_vg)                         [cd/m²]
//   sun, direct    L_sun(x) = (ρ/π) · E_vn · max(n·s, 0) · V(x) · Π τ_p(θ_sun)        [cd/m²]
//   sun, bounced   L_b(v)   = (ρ_v/π) · E_vn · B_v                                   [cd/m²]
// with L_i the sky's SH coefficients (cd/m²), L_g the ground luminance (cd/m²), E_vn the direct normal
// illuminance of the sun (lx), s the unit sun direction (ENU), V the sun visibility (shadow map filtered as
// SunPenumbra says, or
// the per-vertex array, or 1), τ_p the transmittance of each pane p between x and the sun (shadow-map mode;
// the per-vertex array carries it already), B_v the caller's sun-interreflection factor (illuminance at v from sunlight
// that bounced in the scene, per lux of E_vn; dimensionless). The sky term is evaluated in the vertex
// shader from SSBOs indexed by gl_VertexID (any number of bands; GL_MAX_VERTEX_ATTRIBS = 16 would not
// hold 25+ floats), the sun term per fragment. Pixels not covered by geometry show the analytic sky
// (SkyShaderParams) with the sun's disc. The HDR target is RGBA32F: rgb = linear Rec. 709 RGB whose
// luminance Y = 0.2126 R + 0.7152 G + 0.0722 B is in cd/m², a = Y (cd/m²). A scalar reflectance gives
// grey (R = G = B = Y).
//
// Both sides of opaque triangles are shaded (a back side with −n and the SceneBuffers::back_* arrays);
// thin panes (SceneBuffers::panes) are drawn transparent over the opaque image and the sky, τ(θ) at the view
// angle plus R(θ) × the sky in the mirror direction, and attenuate the direct sun behind them by τ(θ_sun)
// (a sun-transmittance map beside the shadow map). Passes: [shadow map, + sun transmittance with panes] →
// opaque → sky → [panes]; the bracketed ones only when needed.
//
// Per frame only set_lighting() changes (a few hundred bytes: bands² floats + one uniform block); the
// shadow map is re-rendered only when the sun direction or the scene changed.
//
// All calls need the renderer's context current on the calling thread. Errors (shader compile, sizes)
// throw dl::InvalidArgument (bad input) or ContextError (GL failures).

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "daylight/conventions.hpp"
#include "daylight/glazing.hpp"
#include "daylight/sh.hpp"
#include "render/gl/context.hpp"
#include "render/gl/sky_shader.hpp"
#include "render/false_colour.hpp"
#include "render/image.hpp"
#include "render/tone.hpp"

namespace render::gl {

using Vec3 = dl::Vec3;

/// Plain per-vertex arrays of a triangle mesh in the ENU world frame (metres). Spans are read during
/// set_scene() only (copied to GPU buffers).
///
/// Back sides: a fragment is seen from its back when the camera and the vertex normal n lie on opposite
/// sides of the triangle's plane (the geometric plane from the fragment's derivatives, so a winding that
/// disagrees with the normals does not matter). It is shaded with −n: the direct sun for −n (shadow map
/// with the receiver offset along −n) and the back_* arrays in place of the front ones — each one that is
/// empty falls back to the front array (the transfer at vertices is one-sided: the front side's sky light
/// then shows on both sides).
///
/// Panes (thin glazing, dl::Glazing): triangles t with triangle_pane[t] ≥ 0. They are not lit, write no
/// depth and cast no opaque shadow; they are drawn after the opaque surfaces and the sky, multiplying
/// what lies behind them by τ(θ) at the view angle and adding R(θ) × the analytic sky in the mirror
/// direction (RenderSettings::pane_reflection). Direct sun behind panes is multiplied by τ(θ_sun) of the
/// panes between the surface and the sun (a transmittance map beside the shadow map, SunShadow::ShadowMap;
/// the per-vertex visibility already carries τ). A scene without panes draws no pane pass. Overlapping panes:
/// their τ multiply in any order (dst ← R·L + τ·dst by dual-source blending), but a farther pane's reflection
/// is attenuated by a nearer one only when the farther is drawn first (triangle order; not sorted).
struct SceneBuffers {
  int bands = 0;                            ///< SH bands n of `transfer`, [1, 64]; n² coefficients per vertex
  std::span<const float> positions;         ///< 3 per vertex, metres
  std::span<const float> normals;           ///< 3 per vertex, unit
  std::span<const float> reflectance;       ///< 1 (luminous) or 3 (linear Rec. 709 RGB) per vertex, [0, 1]
  std::span<const float> transfer;          ///< n² per vertex: sky transfer T_i (dimensionless)
  std::span<const float> ground_transfer;   ///< 1 per vertex T_g, or empty (= 0, no ground term)
  std::span<const float> sun_visibility;    ///< 1 per vertex in [0, 1], or empty (then PerVertex mode = 1)
  std::span<const float> sun_bounce;        ///< 1 per vertex B_v (per lux of E_vn), or empty (= 0)
  std::span<const std::uint32_t> indices;   ///< 3 per triangle, counter-clockwise seen from the front
  // The back side (normal −n) of each vertex; each empty = the front array's values.
  std::span<const float> back_transfer;         ///< n² per vertex, or empty
  std::span<const float> back_ground_transfer;  ///< 1 per vertex, or empty (= 0 where back_transfer is given)
  std::span<const float> back_sun_visibility;   ///< 1 per vertex in [0, 1], or empty
  std::span<const float> back_sun_bounce;       ///< 1 per vertex, or empty
  // Glazing.
  std::span<const dl::Glazing> panes;           ///< pane types (each must validate())
  std::span<const std::int32_t> triangle_pane;  ///< empty (all opaque) or 1 per triangle: index into panes, −1 opaque
};

/// Nodes of the renderer's per-pane optics table: τ(c) and R(c) at c_j = (j/(kPaneTableNodes − 1))² (c = |cos θ|
/// between the ray and the pane's geometric normal; nodes uniform in √c, dense toward grazing incidence where
/// the Fresnel curves bend), linearly interpolated in √c in the shader. Error against dl::Glazing: ≤ 3·10⁻⁵
/// for c ≥ 0.02 (θ ≤ 88.9°); ≤ 6·10⁻⁴ below, at the clamp of the Tregenza–Sharples polynomial (c ≈ 0.009)
/// (renderer_glass_gl_test). Tabulating dl::Glazing keeps one definition of τ(θ) for the simulation and the
/// picture.
inline constexpr int kPaneTableNodes = 257;
/// The table of one pane: 2 floats per node, (τ_j, R_j) = (pane.transmittance(c_j), pane.reflectance(c_j)).
std::vector<float> pane_optics_table(const dl::Glazing& pane);
/// The shader's interpolation of such a table at c ∈ [0, 1] (clamped; linear in √c); component 0 = τ, 1 = R.
double pane_optics_at(std::span<const float> table, double abs_cos_incidence, int component);

/// Axis-aligned bounds of a position array (metres). Empty input gives min = max = 0.
struct Bounds {
  Vec3 min{0.0}, max{0.0};
  Vec3 center() const { return 0.5 * (min + max); }
  double radius() const { return 0.5 * glm::length(max - min); }
};
Bounds bounds_of(std::span<const float> positions);
/// Bounds of what a default view should show: the vertices above the scene's lowest level
/// (z > z_min + 10⁻³ × extent), so that a large ground plane does not shrink the buildings on it to a few
/// pixels; all vertices when nothing stands above the lowest level.
Bounds focus_bounds_of(std::span<const float> positions);

/// Pinhole camera in the world frame.
struct Camera {
  Vec3 position{0.0, -10.0, 2.0};  ///< metres
  Vec3 target{0.0, 0.0, 0.0};      ///< metres; must differ from position
  Vec3 up{0.0, 0.0, 1.0};          ///< world up hint (ENU zenith); not parallel to the view direction
  double vertical_fov_rad = 0.8726646259971648;  ///< (0, π), default 50°
  double near_m = 0.0;             ///< 0 = automatic from the scene bounds
  double far_m = 0.0;              ///< 0 = automatic
};

/// A default view that frames `bounds` for the aspect ratio width/height: looking from the south-south-west
/// (azimuth 200°) down 25° at the centre, at the distance where the bounding sphere fits the narrower fov.
Camera frame_bounds(const Bounds& bounds, double aspect, double vertical_fov_rad = 0.8726646259971648);

/// Per-frame lighting (the "few hundred bytes"): sky SH, ground, sun, analytic sky for the background.
struct Lighting {
  std::vector<double> sky_coefficients;     ///< bands² SH coefficients of the sky luminance, cd/m²
  double ground_luminance_cd_m2 = 0.0;      ///< L_g, ≥ 0
  Vec3 sun_direction{0.0, 0.0, 1.0};        ///< unit ENU vector toward the sun
  double sun_normal_illuminance_lx = 0.0;   ///< E_vn, ≥ 0; 0 = no sun term, no disc
  double sun_angular_radius_rad = 0.004654; ///< (0, 0.1], for the disc: L_disc = E_vn / (2π(1 − cos r))
  SkyShaderParams sky;                      ///< analytic sky drawn behind the scene
};

enum class SunShadow {
  Off,        ///< V = 1 (no occlusion of the sun)
  ShadowMap,  ///< depth map fitted to the scene bounds, filtered (SunPenumbra), slope-scaled bias
  PerVertex,  ///< SceneBuffers::sun_visibility interpolated across triangles
  Screen,     ///< one value per pixel of the surface the pixel sees (set_screen_sun_visibility): a still's
              ///< visibility ray-traced by the caller (exact penumbrae, no bias; `daylight render --shadow rays`)
};

/// How SunShadow::ShadowMap filters the shadow edge.
///
/// Physical (percentage-closer soft shadows, PCSS [Fernando 2005, "Percentage-Closer Soft Shadows",
/// NVIDIA whitepaper, eq. 1: w_penumbra = (d_receiver − d_blocker) · w_light / d_blocker], for a light at
/// infinity of angular radius r, where w_light / d_blocker becomes 2 tan r):
///   1. blocker search: the mean light-space depth d_o (m) of the shadow-map texels nearer the sun than the
///      receiver (depth d_r, m) within a disc of radius d_r·tan r (the widest penumbra any occluder inside
///      the light frustum can cast; 16 fixed Vogel-disc samples);
///   2. the penumbra width perpendicular to the sun at the receiver, w = 2·(d_r − d_o)·tan r (m) — the
///      sun's disc of angular radius r seen from the receiver, projected on the occluder's plane;
///   3. visibility = fraction of 32 fixed Vogel-disc samples (each a bilinear depth comparison) of radius
///      w/2 / texel_m that see past the map, each compared against the receiver's plane (receiver-plane
///      depth bias, Isidoro 2006 "Shadow Mapping: GPU-based Tips and Techniques", GDC), clamped to
///      [max(pcf_radius, 0.5), penumbra_max_radius_texels] texels.
/// Exact for one planar occluder layer parallel to the map (orthographic light: the map's texels are
/// metres perpendicular to the sun); with several occluder layers at different depths, d_o is their mean.
/// Domain and singular behaviour: no blocker (d_o ≥ d_r everywhere in the search disc) → V = 1 without
/// filtering; r = 0 or d_r − d_o → 0 (contact) → the minimum radius; the sun at the horizon: the map looks
/// along the ground, receiver slopes are clamped to 10 m/m (surfaces within ~6° of the sun's direction get
/// the plain slope-scaled bias only). The map cannot resolve an edge finer than about one texel (one
/// bilinear comparison: a 10–90 % width of 0.8 texel), so narrower penumbrae come out at the floor set by
/// the minimum radius: a 10–90 % width of ~1.5 texels with pcf_radius 1, ~1.1 texels with 0 (measured). Beyond a radius of ~6 texels the 32 samples lie more than 2 texels apart and the penumbra
/// shows faint steps (≤ 1/32 of the sun step each, smoothed by the bilinear comparison).
/// Measured accuracy (penumbra width, edge position, acne): references/shadow_accuracy.md.
///
/// Fixed: the former PCF, (2·pcf_radius + 1)² bilinear comparisons on a square of texels, whatever the
/// geometry (the penumbra is as wide as the kernel: ~2·pcf_radius + 1 texels).
enum class SunPenumbra {
  Physical,
  Fixed,
};

/// The shadow-map defaults (shadow_map_size 2048, physical penumbra with pcf_radius 1, slope_bias 2,
/// constant_bias 2, normal_offset_texels 1.5) against references/shadow_accuracy.md (1 m cube and a faceted
/// sphere on a 4 m ground, sun 45° high, penumbra measured on the ground): the 10–90 % penumbra width within
/// 1 % of the sun disc's geometry where it spans ≥ 3 map texels (+7 % at 1.6 texels; below 1 texel the
/// map's floor, ~1.5 texels, shows); the shadow edge 2.7 mm short at 2048 texels (mostly the normal offset,
/// δ cot α with δ = 1.5 texels and α the sun's altitude); no acne. The biases serve both penumbra modes:
/// the fixed PCF gets acne below them (20 % of the sphere at half the biases), the physical filter, which
/// follows the receiver's plane, showed none down to a quarter of them (edge error +0.5 mm) — a caller that
/// wants tight contact shadows in the physical mode may lower them; sloped receivers under a low sun were not
/// measured. 2048 texels: the map resolves the physical penumbra wherever its 10–90 % width (1.37 d tan r at
/// a distance d behind the occluder) is ≥ ~1.5 texels (1.01 D / 2048 for a scene of bounding diameter D),
/// i.e. for d ≥ ~D / 17 (a 50 m scene: receivers more than 3 m behind the occluder; nearer ones get the
/// ~1.5-texel floor); a finer map costs time at each shadow-map update (the sun moving) and 4 bytes per texel.
struct RenderSettings {
  SunShadow sun_shadow = SunShadow::ShadowMap;
  bool sky_term = true;           ///< Σ L_i T_i + L_g T_g
  bool sun_term = true;           ///< direct sun
  bool sun_bounce = true;         ///< interreflected sunlight (needs SceneBuffers::sun_bounce)
  bool draw_sky = true;           ///< analytic sky background; off = black (0 cd/m²)
  bool sun_disc = true;           ///< the sun's disc in the background
  /// Texels per side, [64, 8192]. The map covers the scene's bounding sphere (diameter D m, seen from the
  /// sun, with a 1 % margin): one texel is 1.01 D / size metres perpendicular to the sun.
  int shadow_map_size = 2048;
  SunPenumbra sun_penumbra = SunPenumbra::Physical;  ///< shadow-edge filter (SunPenumbra)
  /// [0, 4] texels. Fixed: the PCF kernel, (2r+1)² bilinear comparisons (1: 3×3 = 4×4 texels). Physical:
  /// the minimum radius of the penumbra disc (0 counts as 0.5 texel; 1 = the map's resolution, see
  /// SunPenumbra).
  int pcf_radius = 1;
  /// Physical: the largest penumbra-disc radius, [1, 64] texels (bounds the blocker search and the
  /// filter; a wider physical penumbra is cut to it).
  int penumbra_max_radius_texels = 16;
  float slope_bias = 2.0f;        ///< glPolygonOffset factor in the shadow pass
  float constant_bias = 2.0f;     ///< glPolygonOffset units in the shadow pass
  /// The offset clamped to this many texels of depth, [0.1, 1000] (glPolygonOffsetClamp, GL 4.6 or
  /// ARB/EXT_polygon_offset_clamp; unclamped where the GL has neither). An occluder seen nearly edge-on by
  /// the sun (a wall the sun grazes) has a huge depth slope, and the unclamped slope-scaled offset pushed it
  /// behind the floor at its foot: a lit strip along the junction (the side-lit room under a south sun,
  /// references/render_accuracy.md). Receivers within ~atan(1/8) ≈ 7° of the sun's direction get less than
  /// their slope needs (acne possible; their sun is ≤ 12 % of E_vn).
  float max_bias_texels = 8.0f;
  float normal_offset_texels = 1.5f;  ///< receiver offset along n, in shadow-map texels
  /// Panes add R(θ) × the analytic sky (and the sun's disc) in the mirror direction. The scene is not in
  /// the reflection: a pane seen from inside a room reflects the sky, not the room (a few % too bright
  /// there, where the room would add ~8 % of its own, dimmer luminance). Needs draw_sky.
  bool pane_reflection = true;
};

/// Tone reproduction on the GPU: a GLSL function and its uniforms (render::tone provides the operators).
/// `source` must define `vec3 tone_map(vec3 rgb_cd_m2, float Y_cd_m2)` returning display-linear RGB in
/// [0, 1] (sRGB encoding is applied after it unless `encode_srgb` is false); uniforms are float scalars set
/// by name before the pass (unknown names are ignored).
struct ToneShader {
  std::string source;
  std::vector<std::pair<std::string, float>> uniforms;
  bool encode_srgb = true;
};
/// A plain exposure operator (display = k · rgb, clamped), used when no tone operator is given:
/// k = 1 / (white_cd_m2).
ToneShader linear_tone_shader(double white_cd_m2);
/// The render::tone operator of a resolved curve (render/tone_glsl.hpp: daylight_tone_map, then
/// daylight_display_encode — clamp and sRGB), equal to render::tone_map_rgb + display_encode on the CPU.
ToneShader tone_shader(const render::ToneCurve& curve);
/// False colour of the pixel luminance (spec.quantity should be Luminance; values in cd/m²), equal to
/// render::false_colour on the CPU. The legend is drawn on the CPU (render::with_legend) after read-back.
ToneShader false_colour_shader(const render::FalseColourSpec& spec);

struct FrameTimes {
  double cpu_submit_ms = 0.0;  ///< CPU time spent issuing the draw calls
  /// GPU time of the PREVIOUS frame from timestamp queries, read without stalling (0 until available).
  /// On llvmpipe timestamps are taken when commands are queued, so this is not a render time there.
  double gpu_ms = 0.0;
  bool shadow_map_updated = false;
};

class Renderer {
 public:
  /// Creates the programs and an HDR target of width × height pixels ([1, 16384]); `context` is current.
  Renderer(Context& context, int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  void resize(int width, int height);
  int width() const { return m_width; }
  int height() const { return m_height; }

  /// Uploads the mesh and its transfer. Throws InvalidArgument on inconsistent sizes (naming the array),
  /// out-of-range indices or bands, or more transfer data than one SSBO may hold.
  void set_scene(const SceneBuffers& scene);
  int bands() const { return m_bands; }
  std::size_t vertex_count() const { return m_vertex_count; }
  const Bounds& scene_bounds() const { return m_bounds; }
  /// Replace the per-vertex sun visibility / bounce (when the caller recomputes them for a new sun); `back`
  /// (the back sides', SceneBuffers) empty keeps whatever the back side had.
  void update_sun_visibility(std::span<const float> visibility, std::span<const float> back = {});
  void update_sun_bounce(std::span<const float> bounce, std::span<const float> back = {});
  std::size_t pane_triangle_count() const { return m_pane_index_count / 3; }
  /// SunShadow::Screen: the sun visibility of the surface each pixel sees, row 0 at the top (as read_*),
  /// width × height of this renderer, values in [0, 1]. InvalidArgument otherwise.
  void set_screen_sun_visibility(const render::ImageF& visibility);
  /// Whether the shadow pass clamps its offset (RenderSettings::max_bias_texels; false: the GL lacks it).
  bool clamps_shadow_bias() const { return m_offset_clamp != nullptr; }

  /// Per-frame lighting; sky_coefficients must hold at least bands² values (extra bands are ignored,
  /// missing ones throw). Uploads bands² floats and one uniform block.
  void set_lighting(const Lighting& lighting);
  void set_settings(const RenderSettings& settings);
  const RenderSettings& settings() const { return m_settings; }

  /// Renders scene + sky into the HDR target.
  FrameTimes render(const Camera& camera);
  /// Tone-maps the HDR target into the 8-bit display target, or into framebuffer `target_framebuffer`
  /// (0 = a window's default framebuffer) when `to_display_target` is false.
  void tone_map(const ToneShader& tone, bool to_display_target = true, unsigned target_framebuffer = 0);

  /// Read-backs (row 0 = top, as in image files).
  ImageF read_luminance();     ///< cd/m²
  ImageRgbF read_rgb();        ///< linear RGB, Y in cd/m²
  Image8 read_display();       ///< sRGB 8-bit after tone_map()

  /// Unit world direction of the ray through pixel centre (x + ½, y + ½) (row 0 = top) for `camera`.
  Vec3 pixel_direction(const Camera& camera, double x, double y) const;

 private:
  void create_targets();
  void render_shadow_map();
  void render_sun_transmittance(int size);
  void draw_panes();
  void update_vertex_array(const char* name, unsigned binding, std::span<const float> values, bool& has);

  Context& m_context;
  const Functions& m_gl;
  int m_width = 0, m_height = 0;
  int m_bands = 0;
  std::size_t m_vertex_count = 0;
  std::size_t m_index_count = 0;       // all triangles: the opaque ones first, then the panes
  std::size_t m_pane_index_count = 0;  // the panes' (the last of the index buffer)
  int m_reflectance_components = 1;
  bool m_has_ground = false, m_has_visibility = false, m_has_bounce = false;
  bool m_has_back_transfer = false, m_has_back_ground = false, m_has_back_visibility = false,
       m_has_back_bounce = false;
  Bounds m_bounds;
  RenderSettings m_settings;
  Lighting m_lighting;
  bool m_shadow_dirty = true;
  // glPolygonOffsetClamp or …EXT as the GL offers it (RenderSettings::max_bias_texels), null without
  PFNGLPOLYGONOFFSETCLAMPPROC m_offset_clamp = nullptr;
  unsigned m_screen_sun = 0;  // SunShadow::Screen: R32F, width × height (0: not set)
  Vec3 m_shadow_sun{0.0};
  std::array<float, 16> m_light_view_proj{};
  double m_shadow_texel_m = 0.0;
  double m_shadow_depth_range_m = 0.0;  // far − near of the light frustum (depth 0…1 ↔ metres)
  // GL objects
  unsigned m_vao = 0;
  unsigned m_index_buffer = 0;
  std::array<unsigned, 14> m_buffers{};  // SSBOs by binding (renderer.cpp: Binding); 0 = none (a dummy is bound)
  unsigned m_dummy_buffer = 0;
  unsigned m_frame_ubo = 0;
  unsigned m_scene_program = 0, m_shadow_program = 0, m_sky_program = 0;
  unsigned m_pane_program = 0, m_pane_sun_program = 0;
  std::map<std::string, unsigned> m_tone_programs;  // by fragment source (one per operator/mode)
  unsigned m_hdr_fbo = 0, m_hdr_color = 0, m_hdr_depth = 0;
  unsigned m_ldr_fbo = 0, m_ldr_color = 0;
  unsigned m_shadow_fbo = 0, m_shadow_depth = 0;
  unsigned m_shadow_raw_sampler = 0;  // the shadow map's raw depth (no comparison, nearest): blocker search
  unsigned m_sun_tau_fbo = 0, m_sun_tau = 0;  // R32F: product of τ(θ_sun) of the panes nearer the sun
  int m_shadow_size = 0, m_sun_tau_size = 0;
  std::array<unsigned, 2> m_queries{};
  bool m_query_pending = false;
  double m_last_gpu_ms = 0.0;
};

}  // namespace render::gl
