#include "render/tone_glsl.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "colour_tables.hpp"
#include "daylight/error.hpp"

namespace render {

// Mirrors tone.cpp (srgb_encode/decode, tone_map_luminance, tone_map_rgb, display_encode) and
// false_colour.cpp (colour_map, scale_position, banded_position, false_colour) — same formulas and
// citations; change both together.
namespace {

constexpr std::string_view kSource = R"GLSL(
// ---- render::tone (render/tone_glsl.hpp) --------------------------------------------------------------
// sRGB transfer function [IEC61966-2-1, 5.2 / 5.3]; input clamped to [0, 1].
float daylight_srgb_encode(float v) {
  v = clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}
vec3 daylight_srgb_encode(vec3 v) {
  return vec3(daylight_srgb_encode(v.r), daylight_srgb_encode(v.g), daylight_srgb_encode(v.b));
}
float daylight_srgb_decode(float c) {
  c = clamp(c, 0.0, 1.0);
  return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

// World luminance [cd/m2] -> display-relative linear luminance (1 = display white), not clamped.
// op: 0 exposure, 1 Reinhard 2002 eq. 4, 2 Ward 1994, 3 Tumblin-Rushmeier 1999; k = ToneCurve::k.
float daylight_tone_map_luminance(float L_w, int op, vec4 k) {
  if (!(L_w > 0.0)) return 0.0;
  if (op == 1) {
    float L = k.x * L_w;
    return L * (1.0 + L * k.y) / (1.0 + L);
  }
  if (op == 3) return k.x * pow(k.y * L_w, k.z);
  return k.x * L_w;  // exposure, Ward: linear scale
}

// RGB [cd/m2, linear Rec. 709 primaries] -> display-relative linear RGB (luminance ratio on each channel).
vec3 daylight_tone_map(vec3 rgb, int op, vec4 k) {
  float L_w = dot(rgb, vec3(0.2126, 0.7152, 0.0722));
  if (!(L_w > 0.0)) return vec3(0.0);
  return max(rgb, vec3(0.0)) * (daylight_tone_map_luminance(L_w, op, k) / L_w);
}

// Clip to [0, 1] and sRGB-encode (write to a non-sRGB RGBA8 target).
vec3 daylight_display_encode(vec3 linear_display) {
  return daylight_srgb_encode(clamp(linear_display, 0.0, 1.0));
}

// map 0: Turbo [Mikhailov2019], the published 256-entry table (daylight_turbo_table, generated from the same
// C++ table), linearly interpolated; map 1: Viridis [vanDerWalt2015], degree-6 fit (M. Zucker 2020).
// t clamped to [0, 1]; result sRGB-encoded in [0, 1].
vec3 daylight_colour_map(int map, float t) {
  t = clamp(t, 0.0, 1.0);
  if (map == 1) {
    const vec3 c0 = vec3(0.2777273272234177, 0.005407344544966578, 0.3340998053353061);
    const vec3 c1 = vec3(0.1050930431085774, 1.404613529898575, 1.384590162594685);
    const vec3 c2 = vec3(-0.3308618287255563, 0.214847559468213, 0.09509516302823659);
    const vec3 c3 = vec3(-4.634230498983486, -5.799100973351585, -19.33244095627987);
    const vec3 c4 = vec3(6.228269936347081, 14.17993336680509, 56.69055260068105);
    const vec3 c5 = vec3(4.776384997670288, -13.74514537774601, -65.35303263337234);
    const vec3 c6 = vec3(-5.435455855934631, 4.645852612178535, 26.3124352495832);
    return clamp(c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * (c5 + t * c6))))), 0.0, 1.0);
  }
  float x = 255.0 * t;
  int i = min(int(floor(x)), 254);
  float f = x - float(i);
  return mix(daylight_turbo_table[i], daylight_turbo_table[i + 1], f);
}

// False colour of a value (cd/m2 or lx). mode = (map, scale 0 linear / 1 log10, bands 0 = continuous),
// range = (min, max), or (log10 min, log10 max) for the log scale (FalseColourGpu). NaN -> grey 128/255.
vec3 daylight_false_colour(float value, ivec3 mode, vec2 range) {
  if (isnan(value)) return vec3(128.0 / 255.0);
  float t;
  if (mode.y == 1) {
    t = value > 0.0 ? (log2(value) * 0.30102999566398120 - range.x) / (range.y - range.x) : 0.0;
  } else {
    t = (value - range.x) / (range.y - range.x);
  }
  t = clamp(t, 0.0, 1.0);
  if (mode.z > 0) {
    float n = float(mode.z);
    t = (min(floor(t * n), n - 1.0) + 0.5) / n;
  }
  return daylight_colour_map(mode.x, t);
}
// ---- end render::tone ---------------------------------------------------------------------------------
)GLSL";

std::string build_source() {
  std::string table = "// Turbo table [Mikhailov2019] (render/tone/src/turbo_table.cpp)\nconst vec3 daylight_turbo_table[256] = vec3[256](\n";
  char buf[96];
  for (std::size_t i = 0; i < detail::kTurboTable.size(); ++i) {
    const auto& c = detail::kTurboTable[i];
    std::snprintf(buf, sizeof buf, "  vec3(%.5f, %.5f, %.5f)%s\n", c[0], c[1], c[2], i + 1 < detail::kTurboTable.size() ? "," : "");
    table += buf;
  }
  table += ");\n";
  const std::size_t at = kSource.find("// map 0: Turbo");
  return std::string(kSource.substr(0, at)) + table + std::string(kSource.substr(at));
}

}  // namespace

std::string_view tone_glsl_source() {
  static const std::string source = build_source();
  return source;
}

FalseColourGpu false_colour_gpu(const FalseColourSpec& spec) {
  if (!spec.band_edges.empty())
    throw dl::InvalidArgument("false colour with explicit band edges is CPU only (the shader takes equal bands)");
  validate(spec);
  FalseColourGpu g;
  g.mode = {static_cast<int>(spec.map), static_cast<int>(spec.scale), spec.bands};
  if (spec.scale == FalseColourScale::Log)
    g.range = {static_cast<float>(std::log10(spec.min_value)), static_cast<float>(std::log10(spec.max_value))};
  else
    g.range = {static_cast<float>(spec.min_value), static_cast<float>(spec.max_value)};
  return g;
}

}  // namespace render
