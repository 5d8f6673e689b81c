// `daylight render`: a scene lit by a physical sky and sun, rendered headless with the OpenGL PRT renderer
// (render/gl) into an EXR of absolute luminance (cd/m², plus linear RGB) and/or a tone-mapped or
// false-colour PNG. The precomputation (per-vertex transfer, sun visibility and bounce) is in
// gl_prt_scene.hpp; the physics in daylight/*.hpp; tone reproduction in render/tone.hpp.
//
// `--reference --paths N`: the same camera, scene, sky and sun traced per pixel by the brute-force path
// tracer (dl::reference_illuminance; CPU, Embree, deterministic, no GL context) into the same EXR/PNG: a
// pixel that sees a surface shows L = tau_view (rho E + tau_d E_behind)/pi, E the tracer's illuminance on
// the side it sees (tau_d: translucent surfaces); a pixel that sees no surface shows the sky (with the
// sun's disc) or the ground luminance x tau_view. Pane reflections are not traced: compare against a PRT
// render with --no-pane-reflection where panes are in view. `--compare REF.exr`: the luminance error of
// this render against such a reference over the pixels that see a surface (sky and window pixels
// excluded), overall and per material.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <filesystem>
#include <map>
#include <span>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/command.hpp"
#include "apps/image_io.hpp"
#include "apps/sky_options.hpp"
#include "apps/progress.hpp"
#include "daylight/error.hpp"
#include "daylight/pipeline/study.hpp"
#include "daylight/transfer/transfer.hpp"
#include "daylight/sky.hpp"
#include "daylight/version.hpp"
#include "gl_prt_scene.hpp"
#include "render/false_colour.hpp"
#include "render/gl/context.hpp"
#include "render/gl/renderer.hpp"
#include "render/gl/sky_lighting.hpp"
#include "render/tone.hpp"

namespace {

struct Options {
  apps::glprt::PrtSceneOptions scene;
  apps::SkyOptions sky;
  apps::SunOptions sun;
  std::string camera_position, camera_target;
  double fov_deg = 50.0;
  int width = 1280, height = 720;
  std::string exr, png;
  std::string shadow = "rays";
  int shadow_rays = 64;
  int shadow_map_size = 2048;
  std::string penumbra = "physical";
  std::string tone = "reinhard";
  std::optional<double> ev100;
  double display_max_cd_m2 = 100.0;
  bool false_colour = false;
  double fc_min = 0.0, fc_max = 0.0;
  std::string fc_scale = "log";
  int fc_bands = 0;
  bool no_sky = false;
  bool no_pane_reflection = false;
  bool reference = false;
  int paths = 256;
  int reference_bounces = 8;
  std::string compare, compare_png;
  bool quiet = false;
  std::string command_line;
};

render::gl::SunShadow parse_shadow(const std::string& s) {
  if (s == "map") return render::gl::SunShadow::ShadowMap;
  if (s == "vertex") return render::gl::SunShadow::PerVertex;
  if (s == "off") return render::gl::SunShadow::Off;
  if (s == "rays") return render::gl::SunShadow::Screen;
  throw dl::InvalidArgument("--shadow = '" + s + "' is not one of rays, map, vertex, off");
}

// Unit view directions of the pixel centres, row 0 at the top: the renderer's camera (look-at with its up
// fallback, vertical fov, aspect width/height), written out independently of its matrices.
std::vector<dl::Vec3> pixel_directions(const render::gl::Camera& c, int width, int height) {
  const dl::Vec3 f = glm::normalize(c.target - c.position);
  dl::Vec3 up = c.up;
  if (glm::length(glm::cross(f, glm::normalize(up))) < 1e-6) up = std::abs(f.z) > 0.0 ? dl::Vec3{0, 1, 0} : dl::Vec3{0, 0, 1};
  const dl::Vec3 right = glm::normalize(glm::cross(f, up)), cam_up = glm::cross(right, f);
  const double t = std::tan(0.5 * c.vertical_fov_rad), aspect = static_cast<double>(width) / height;
  std::vector<dl::Vec3> d(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double nx = 2.0 * (x + 0.5) / width - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / height;
      d[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] =
          glm::normalize(f + (nx * t * aspect) * right + (ny * t) * cam_up);
    }
  return d;
}

// The EXR attributes every render carries: sun, sky, time and place when given, the command line.
apps::ImageAttributes image_attributes(const Options& o, const dl::Sky& sky, const apps::ResolvedSun& sun) {
  apps::RenderMetadata meta = apps::sky_image_metadata(sky, sun, o.sun);
  meta.command_line = o.command_line;
  return meta.to_attributes();
}

// The false-colour scale of a luminance PNG: --fc-* options, the defaults from the image (max, max/1000).
render::FalseColourSpec luminance_false_colour(const Options& o, const render::ImageF& luminance) {
  render::FalseColourSpec fc;
  fc.quantity = render::PhotometricQuantity::Luminance;
  fc.scale = render::parse_false_colour_scale(o.fc_scale);
  const render::LuminanceStats stats = render::compute_luminance_stats(luminance);
  fc.max_value = o.fc_max > 0.0 ? o.fc_max : std::max(stats.max_cd_m2, 1e-3);
  fc.min_value = o.fc_min > 0.0 ? o.fc_min : (fc.scale == render::FalseColourScale::Log ? fc.max_value * 1e-3 : 0.0);
  fc.bands = o.fc_bands;
  render::validate(fc);
  return fc;
}

// The tone curve of a PNG: --tone, --ev, --display-max, metered from the image.
render::ToneCurve tone_curve(const Options& o, const render::ImageRgbF& rgb) {
  render::ToneSettings ts;
  ts.op = render::parse_tone_operator(o.tone);
  ts.ev100 = o.ev100;
  ts.display_max_cd_m2 = o.display_max_cd_m2;
  return render::resolve_tone_curve(ts, render::compute_luminance_stats(rgb));
}

// The camera of --camera-position/--camera-target/--fov, or the default view framing `positions`
// (x, y, z per vertex): the same for the PRT render and the reference.
render::gl::Camera resolve_camera(const Options& o, std::span<const float> positions) {
  render::gl::Camera camera;
  if (o.camera_position.empty())
    return render::gl::frame_bounds(render::gl::focus_bounds_of(positions), static_cast<double>(o.width) / o.height,
                                    dl::deg_to_rad(o.fov_deg));
  camera.position = apps::glprt::parse_vec3(o.camera_position, "--camera-position");
  camera.target = apps::glprt::parse_vec3(o.camera_target, "--camera-target");
  if (glm::length(camera.target - camera.position) <= 0.0)
    throw dl::InvalidArgument("--camera-target must differ from --camera-position");
  camera.vertical_fov_rad = dl::deg_to_rad(o.fov_deg);
  return camera;
}

// --shadow rays: the sun's visibility of the surface each pixel's centre ray meets first (the renderer's
// pixels, pixel_directions), `rays` rays over the sun's disc (dl::sun_visibility: the fixed disc pattern,
// τ(θ) of the panes on the way), on the scene the PRT renders (refined). Exact penumbrae and no shadow-map
// bias or leaks, to the disc sampling (1/rays steps). Adaptive: first the kProbeRays-ray disc pattern per
// pixel; only pixels where those do not all agree (0 < V < 1: a penumbra, or panes) are traced with all
// `rays` (an occluder that blocks part of the disc but none of the probe directions, narrower than their
// ~r/2 spacing, is missed: V = 1 there). A surface whose face turns away from the sun gets V = 0 (its
// smoothed shading normal may still face the sun near a terminator). One image per camera, so a still's
// (view and animate move the camera or the sun every frame: they use the shadow map). Pixels that see no
// surface get 1 (unused).
render::ImageF screen_sun_visibility(const dl::RayScene& scene, const dl::Sky& sky, const render::gl::Camera& camera,
                                     int width, int height, int rays, int threads) {
  constexpr int kProbeRays = 8;
  render::ImageF out(width, height, 1.0f);
  if (!sky.has_sun()) return out;
  const auto dirs = pixel_directions(camera, width, height);
  const auto hits = dl::trace_view_rays(scene, std::vector<dl::Vec3>(dirs.size(), camera.position), dirs, threads);
  std::vector<dl::SamplePoint> pts;
  std::vector<std::size_t> pixel;
  const auto w = static_cast<std::size_t>(width);
  for (std::size_t k = 0; k < hits.size(); ++k) {
    if (hits[k].triangle < 0) continue;
    if (glm::dot(hits[k].normal, sky.sun_direction()) > 0.0) {
      pts.push_back({hits[k].position, hits[k].normal});
      pixel.push_back(k);
    } else {
      out.at(static_cast<int>(k % w), static_cast<int>(k / w)) = 0.0f;
    }
  }
  dl::SunSettings ss;
  ss.threads = threads;
  ss.disc_samples = std::min(rays, kProbeRays);
  std::vector<double> v(pts.size());
  dl::sun_visibility(scene, pts, sky.sun_direction(), sky.sun_angular_radius_rad(), ss, v);
  if (rays > kProbeRays) {
    std::vector<dl::SamplePoint> again;
    std::vector<std::size_t> slot;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (v[i] > 0.0 && v[i] < 1.0) {
        again.push_back(pts[i]);
        slot.push_back(i);
      }
    std::vector<double> full(again.size());
    ss.disc_samples = rays;
    dl::sun_visibility(scene, again, sky.sun_direction(), sky.sun_angular_radius_rad(), ss, full);
    for (std::size_t j = 0; j < again.size(); ++j) v[slot[j]] = full[j];
  }
  for (std::size_t i = 0; i < pts.size(); ++i)
    out.at(static_cast<int>(pixel[i] % w), static_cast<int>(pixel[i] / w)) = static_cast<float>(std::clamp(v[i], 0.0, 1.0));
  return out;
}

struct ReferenceImage {
  render::ImageF luminance;
  render::ImageF standard_error;  // per pixel, cd/m² (0 where the pixel sees no surface): channel "Y_se"
  double mean_relative_se = 0.0;  // of the surface pixels' L: the tracer's own noise
  std::size_t surface_pixels = 0;
  double wall_s = 0.0;
};

ReferenceImage reference_image(const dl::SceneGeometry& geometry, const dl::Sky& sky, const render::gl::Camera& camera,
                               int width, int height, bool draw_sky, int paths, int bounces, int threads, bool quiet) {
  const dl::RayScene scene(geometry);
  const auto dirs = pixel_directions(camera, width, height);
  const auto hits = dl::trace_view_rays(scene, std::vector<dl::Vec3>(dirs.size(), camera.position), dirs, threads);
  const double eps = scene.ray_epsilon_m();
  // The surface points: the side each pixel sees and, for translucent surfaces, the side behind it.
  constexpr std::size_t kNone = SIZE_MAX;
  std::vector<dl::SamplePoint> pts;
  std::vector<std::size_t> front(hits.size(), kNone), behind(hits.size(), kNone);
  for (std::size_t k = 0; k < hits.size(); ++k) {
    const dl::ViewHit& h = hits[k];
    if (h.triangle < 0) continue;
    const auto t = static_cast<std::size_t>(h.triangle);
    if (geometry.triangle_reflectance[t] > 0.0) {
      front[k] = pts.size();
      pts.push_back({h.position + eps * h.normal, h.normal});
    }
    if (geometry.diffuse_transmittance(t) > 0.0) {
      behind[k] = pts.size();
      pts.push_back({h.position - eps * h.normal, -h.normal});
    }
  }
  dl::ReferenceSettings rs;
  rs.paths = paths;
  rs.bounces = bounces;
  rs.threads = threads;
  apps::ProgressBar bar("reference image", quiet);
  const dl::ReferenceResult ref =
      dl::reference_illuminance(scene, pts, dl::reference_sky(sky), rs, [&](double f) { return bar.update(f); });
  bar.finish();
  ReferenceImage out{render::ImageF(width, height, 0.0f), render::ImageF(width, height, 0.0f), 0.0, 0, ref.wall_s};
  const double cos_r = std::cos(sky.sun_angular_radius_rad());
  double se_sum = 0.0;
  for (std::size_t k = 0; k < hits.size(); ++k) {
    const dl::ViewHit& h = hits[k];
    double L = 0.0;
    if (h.triangle >= 0) {
      const auto t = static_cast<std::size_t>(h.triangle);
      double E = 0.0, se = 0.0;  // ρ E_this + τ_d E_behind and its standard error (bounded by the sum)
      for (const auto& [slot, f] : {std::pair{front[k], geometry.triangle_reflectance[t]},
                                    std::pair{behind[k], geometry.diffuse_transmittance(t)}}) {
        if (slot == kNone) continue;
        E += f * ref.parts[slot].total_lx();
        se += f * ref.standard_error_lx[slot];
      }
      L = h.pane_transmittance * E / dl::kPi;
      out.standard_error.at(static_cast<int>(k % static_cast<std::size_t>(width)), static_cast<int>(k / static_cast<std::size_t>(width))) =
          static_cast<float>(h.pane_transmittance * se / dl::kPi);
      if (E > 0.0) {
        se_sum += se / E;
        ++out.surface_pixels;
      }
    } else if (draw_sky) {
      const dl::Vec3& d = dirs[k];
      L = sky.luminance_cd_m2(d);
      if (sky.has_sun() && glm::dot(d, sky.sun_direction()) >= cos_r) L += sky.sun_disc_luminance_cd_m2();
      L *= h.pane_transmittance;
    }
    out.luminance.at(static_cast<int>(k % static_cast<std::size_t>(width)), static_cast<int>(k / static_cast<std::size_t>(width))) =
        static_cast<float>(L);
  }
  out.mean_relative_se = out.surface_pixels ? se_sum / static_cast<double>(out.surface_pixels) : 0.0;
  return out;
}

// `--compare REF.exr`: relative luminance error e = L/L_ref − 1 over the pixels that see a surface with
// L_ref > 0 (sky and window pixels excluded), overall, per material and over the wall junctions (pixels
// within 2 px of a pixel that sees a surface of another orientation, n·n' < 0.9, less than 0.25 m away:
// the corners where per-vertex light leaks show); pixels above 1.5 × the reference counted; optionally a
// false-colour map of L/L_ref (0.5 … 1.5; excluded pixels grey).
// The reference's own noise adds to the RMS: with σ = SE/L_ref per pixel (the EXR's Y_se channel),
// E[e²] ≈ (L/L_true − 1)² + (L/L_true)² σ² to second order in σ, neglecting the cross term
// 2 (L/L_true − 1)(L/L_true) σ² (small while |e| ≪ 1) and taking L/L_ref for L/L_true; so "RMS less ref.
// noise" is √max(0, mean e² − mean (L/L_ref)² σ²), meaningful while σ ≪ 1 (printed beside it).
void compare_to_reference(const render::ImageF& L, const std::string& ref_path, const apps::Mesh& mesh,
                          const render::gl::Camera& camera, const std::string& png, int threads) {
  const apps::ExrImage ref = apps::read_exr(ref_path);
  if (!ref.Y) throw dl::InvalidArgument("--compare " + ref_path + ": no Y (luminance) channel");
  if (ref.width != L.width() || ref.height != L.height())
    throw dl::InvalidArgument("--compare " + ref_path + ": " + std::to_string(ref.width) + " x " +
                              std::to_string(ref.height) + " px, this render is " + std::to_string(L.width()) + " x " +
                              std::to_string(L.height()) + " (give the same --width/--height and camera)");
  const auto se_channel = ref.extra.find("Y_se");
  const render::ImageF* se = se_channel == ref.extra.end() ? nullptr : &se_channel->second;
  if (se)
    for (int y = 0; y < se->height(); ++y)
      for (int x = 0; x < se->width(); ++x) {
        const double v = static_cast<double>(se->at(x, y));
        if (!(v >= 0.0 && std::isfinite(v)))
          throw dl::InvalidArgument("--compare " + ref_path + ": Y_se at pixel " + std::to_string(x) + "," +
                                    std::to_string(y) + " = " + dl::format_value(v) + " (valid: finite, >= 0 cd/m2)");
      }
  const dl::SceneGeometry g = mesh.geometry();
  const dl::RayScene scene(g);
  const int w = L.width(), h = L.height();
  const auto dirs = pixel_directions(camera, w, h);
  const auto hits = dl::trace_view_rays(scene, std::vector<dl::Vec3>(dirs.size(), camera.position), dirs, threads);
  auto hit_at = [&](int x, int y) -> const dl::ViewHit& {
    return hits[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
  };
  auto junction = [&](int x, int y) {
    constexpr int kRadiusPx = 2;
    const dl::ViewHit& c = hit_at(x, y);
    for (int dy = -kRadiusPx; dy <= kRadiusPx; ++dy)
      for (int dx = -kRadiusPx; dx <= kRadiusPx; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const dl::ViewHit& o = hit_at(nx, ny);
        if (o.triangle >= 0 && glm::dot(o.normal, c.normal) < 0.9 && glm::length(o.position - c.position) < 0.25)
          return true;
      }
    return false;
  };
  struct Acc {
    std::size_t n = 0, above = 0;
    double sum = 0.0, sum_abs = 0.0, sum_sq = 0.0, sum_noise = 0.0, sum_sigma = 0.0, max_ratio = 0.0;
  };
  std::map<std::string, Acc> by_material;
  Acc all, junctions;
  render::ImageF ratio(w, h, -1.0f);  // below the scale: the no-data grey
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r = ref.Y->at(x, y), v = L.at(x, y);
      const dl::ViewHit& hit = hit_at(x, y);
      if (hit.triangle < 0 || !(r > 0.0)) continue;
      const auto t = static_cast<std::size_t>(hit.triangle);
      const int m = t < mesh.triangle_material.size() ? mesh.triangle_material[t] : -1;
      const std::string name = m >= 0 && static_cast<std::size_t>(m) < mesh.materials.size()
                                   ? mesh.materials[static_cast<std::size_t>(m)].name
                                   : "(none)";
      const double e = v / r - 1.0, sigma = se ? static_cast<double>(se->at(x, y)) / r : 0.0;
      ratio.at(x, y) = static_cast<float>(v / r);
      std::vector<Acc*> sets{&all, &by_material[name]};
      if (junction(x, y)) sets.push_back(&junctions);
      for (Acc* a : sets) {
        ++a->n;
        a->sum += e;
        a->sum_abs += std::abs(e);
        a->sum_sq += e * e;
        a->sum_noise += (v / r) * (v / r) * sigma * sigma;
        a->sum_sigma += sigma;
        a->max_ratio = std::max(a->max_ratio, v / r);
        a->above += v > 1.5 * r ? 1 : 0;
      }
    }
  if (all.n == 0) throw dl::InvalidArgument("--compare " + ref_path + ": no pixel sees a surface lit in the reference");
  auto row = [se](const std::string& what, const Acc& a) {
    if (a.n == 0) return;
    const double n = static_cast<double>(a.n);
    char denoised[32] = "n/a", sigma[32] = "n/a";
    if (se) {
      std::snprintf(denoised, sizeof denoised, "%.2f", 100.0 * std::sqrt(std::max(0.0, (a.sum_sq - a.sum_noise) / n)));
      std::snprintf(sigma, sizeof sigma, "%.2f", 100.0 * a.sum_sigma / n);
    }
    std::printf("| %s | %zu | %+.2f | %.2f | %.2f | %s | %s | %.2f | %zu |\n", what.c_str(), a.n, 100.0 * a.sum / n,
                100.0 * a.sum_abs / n, 100.0 * std::sqrt(a.sum_sq / n), denoised, sigma, a.max_ratio, a.above);
  };
  const auto mean_se = ref.attributes.find("daylight.reference_mean_relative_se");
  std::printf("compare %s (reference mean relative SE per pixel: %s)\n", ref_path.c_str(),
              mean_se == ref.attributes.end() ? "not recorded" : mean_se->second.c_str());
  std::printf("| surface | pixels | bias [%%] | mean abs. [%%] | RMS [%%] | RMS less ref. noise [%%] | ref. SE [%%] | "
              "max L/L_ref | pixels > 1.5 x ref |\n"
              "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  row("all", all);
  for (const auto& [name, a] : by_material) row(name, a);
  row("junctions", junctions);
  std::fflush(stdout);
  if (!png.empty()) {
    render::FalseColourSpec fc;
    fc.quantity = render::PhotometricQuantity::Luminance;
    fc.scale = render::FalseColourScale::Linear;
    fc.min_value = 0.5;
    fc.max_value = 1.5;
    fc.bands = 10;
    fc.title = "L / L_ref";
    render::validate(fc);
    apps::write_png(png, render::with_legend(render::false_colour_image(ratio, fc), fc));
  }
}

int run_reference(const Options& o, const dl::Sky& sky, const apps::ResolvedSun& sun) {
  const apps::Mesh mesh = o.scene.load();
  const dl::SceneGeometry geometry = mesh.geometry();
  if (geometry.triangles.empty()) throw dl::InvalidArgument(o.scene.scene + ": the scene has no triangles");
  std::vector<float> positions;
  positions.reserve(3 * geometry.positions.size());
  for (const auto& p : geometry.positions)
    for (int a = 0; a < 3; ++a) positions.push_back(static_cast<float>(p[a]));
  const render::gl::Camera camera = resolve_camera(o, positions);
  const ReferenceImage ref = reference_image(geometry, sky, camera, o.width, o.height, !o.no_sky, o.paths,
                                             o.reference_bounces, o.scene.threads, o.quiet);
  render::ImageRgbF rgb(o.width, o.height);
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      const float v = ref.luminance.at(x, y);
      rgb.at(x, y) = render::Rgb{v, v, v};  // grey materials: linear RGB = Y
    }
  apps::ImageAttributes attributes = image_attributes(o, sky, sun);
  attributes["daylight.renderer"] = "reference: brute-force path tracer per pixel (dl::reference_illuminance), " +
                                    std::to_string(o.paths) + " paths x " + std::to_string(o.reference_bounces) +
                                    " reflections per surface pixel";
  attributes["daylight.reference_mean_relative_se"] = std::to_string(ref.mean_relative_se);
  if (!o.exr.empty()) apps::write_exr(o.exr, &ref.luminance, &rgb, attributes, {{"Y_se", &ref.standard_error}});
  if (!o.png.empty()) {
    render::Image8 image;
    if (o.false_colour) {
      const render::FalseColourSpec fc = luminance_false_colour(o, ref.luminance);
      image = render::with_legend(render::false_colour_image(ref.luminance, fc), fc);
    } else {
      image = render::tone_map_image(tone_curve(o, rgb), rgb);
    }
    apps::write_png(o.png, image);
  }
  std::cout << "reference_paths " << o.paths << "\n"
            << "reference_surface_pixels " << ref.surface_pixels << "\n"
            << "reference_mean_relative_se " << ref.mean_relative_se << "\n"
            << "reference_wall_s " << ref.wall_s << "\n"
            << "max_luminance_cd_m2 " << render::compute_luminance_stats(ref.luminance).max_cd_m2 << "\n";
  return 0;
}

int run(Options& o) {
  if (o.exr.empty() && o.png.empty()) throw dl::InvalidArgument("give --exr FILE and/or --png FILE");
  dl::require_in_range("--width", o.width, 16, 16384, "px");
  dl::require_in_range("--height", o.height, 16, 16384, "px");
  dl::require_in_range("--fov", o.fov_deg, 1.0, 170.0, "deg");
  dl::require_in_range("--shadow-map-size", o.shadow_map_size, 64, 8192, "texels");
  dl::require_in_range("--shadow-rays", o.shadow_rays, 1, 4096);
  const render::gl::SunShadow shadow = parse_shadow(o.shadow);
  render::parse_tone_operator(o.tone);  // validated before any work (the PNG needs it at the end)
  if (o.ev100) dl::require_in_range("--ev", *o.ev100, -20.0, 40.0, "EV");
  dl::require_in_range("--display-max", o.display_max_cd_m2, 1.0, 1e4, "cd/m2");
  if ((o.camera_position.empty()) != (o.camera_target.empty()))
    throw dl::InvalidArgument("--camera-position and --camera-target go together");
  dl::SkySpec spec = o.sky.spec();
  const apps::ResolvedSun sun = apps::resolve_sky_sun(spec, o.sky, o.sun);
  const dl::Sky sky(spec, sun.angles, sun.earth_sun_distance_au, sun.angular_radius_rad);
  o.scene.validate();
  dl::require_in_range("--paths", o.paths, 1, 100'000'000);
  dl::require_in_range("--reference-bounces", o.reference_bounces, 0, 1000);
  if (o.reference && !o.compare.empty()) throw dl::InvalidArgument("--compare compares a PRT render: drop --reference");
  if (o.compare.empty() && !o.compare_png.empty()) throw dl::InvalidArgument("--compare-png needs --compare REF.exr");
  if (!o.compare.empty() && !std::filesystem::exists(o.compare))
    throw dl::InvalidArgument("--compare " + o.compare + ": no such file");
  if (o.reference) return run_reference(o, sky, sun);

  // The GL context first: fail fast (and clearly) where there is none, before minutes of precomputation.
  render::gl::set_malloc_tunables_for_llvmpipe();
  render::gl::HeadlessContext context;

  apps::glprt::PrtScene scene;
  if (!o.quiet) std::cerr << "daylight render: precomputing transfer of " << o.scene.scene << " ...\n";
  o.scene.quiet = o.quiet;
  scene.prepare(o.scene);
  scene.update_sun(sky, shadow == render::gl::SunShadow::PerVertex, scene.has_bounce());
  if (!o.quiet) std::cerr << "daylight render: " << scene.summary << " (" << scene.precompute_wall_s << " s)\n";

  const render::gl::Camera camera = resolve_camera(o, scene.positions);
  render::gl::Renderer renderer(context, o.width, o.height);
  renderer.set_scene(scene.buffers());
  if (shadow == render::gl::SunShadow::Screen)
    renderer.set_screen_sun_visibility(screen_sun_visibility(scene.ray_scene(), sky, camera, o.width, o.height,
                                                             o.shadow_rays, o.scene.threads));
  render::gl::LightingUpdater updater(scene.bands);
  renderer.set_lighting(updater.update(sky));
  render::gl::RenderSettings settings;
  settings.sun_shadow = shadow;
  settings.shadow_map_size = o.shadow_map_size;
  if (o.penumbra == "fixed") settings.sun_penumbra = render::gl::SunPenumbra::Fixed;
  settings.sun_bounce = scene.has_bounce();
  settings.draw_sky = !o.no_sky;
  settings.pane_reflection = !o.no_pane_reflection;
  renderer.set_settings(settings);
  renderer.render(camera);
  const render::ImageRgbF rgb = renderer.read_rgb();
  const render::ImageF luminance = renderer.read_luminance();

  apps::ImageAttributes attributes = image_attributes(o, sky, sun);
  attributes["daylight.sun_normal_illuminance_lx"] = std::to_string(sky.sun_normal_illuminance_lx());
  attributes["daylight.ground_luminance_cd_m2"] = std::to_string(sky.ground_luminance_cd_m2());
  attributes["daylight.sh_bands"] = std::to_string(scene.bands);
  attributes["daylight.sun_shadow"] = o.shadow;
  attributes["daylight.sun_penumbra"] = o.penumbra;
  attributes["daylight.pane_triangles"] = std::to_string(renderer.pane_triangle_count());
  attributes["daylight.shadow_bias_clamped"] = renderer.clamps_shadow_bias() ? "yes" : "no (GL without polygon_offset_clamp)";
  attributes["daylight.back_sides"] = o.scene.back_sides;
  attributes["daylight.camera"] = "position " + std::to_string(camera.position.x) + "," +
                                  std::to_string(camera.position.y) + "," + std::to_string(camera.position.z) +
                                  " target " + std::to_string(camera.target.x) + "," +
                                  std::to_string(camera.target.y) + "," + std::to_string(camera.target.z) +
                                  " vertical fov " + std::to_string(dl::rad_to_deg(camera.vertical_fov_rad)) + " deg";
  if (!o.exr.empty()) {
    apps::write_exr(o.exr, &luminance, &rgb, attributes);
    if (!o.quiet) std::cerr << "daylight render: wrote " << o.exr << "\n";
  }
  if (!o.png.empty()) {
    render::Image8 image;
    if (o.false_colour) {
      const render::FalseColourSpec fc = luminance_false_colour(o, luminance);
      renderer.tone_map(render::gl::false_colour_shader(fc));
      image = render::with_legend(renderer.read_display(), fc);
    } else {
      renderer.tone_map(render::gl::tone_shader(tone_curve(o, rgb)));
      image = renderer.read_display();
    }
    apps::write_png(o.png, image);
    if (!o.quiet) std::cerr << "daylight render: wrote " << o.png << "\n";
  }
  // The per-material split needs the file's materials: the scene is read once more (only with --compare).
  if (!o.compare.empty()) compare_to_reference(luminance, o.compare, o.scene.load(), camera, o.compare_png, o.scene.threads);
  std::cout << "sun_altitude_deg " << dl::rad_to_deg(sun.angles.altitude_rad) << "\n"
            << "sun_azimuth_deg " << dl::rad_to_deg(sun.angles.azimuth_rad) << "\n"
            << "sky " << sky.model_name() << "\n"
            << "zenith_luminance_cd_m2 " << sky.zenith_luminance_cd_m2() << "\n"
            << "max_luminance_cd_m2 " << render::compute_luminance_stats(luminance).max_cd_m2 << "\n";
  return 0;
}

apps::CommandRun setup_render(CLI::App& app) {
  auto o = std::make_shared<Options>();
  o->scene.add_to(app);
  app.add_option("--camera-position", o->camera_position, "Camera position x,y,z in the ENU world frame [m] "
                                                          "(default: a view that frames the scene)");
  app.add_option("--camera-target", o->camera_target, "Point the camera looks at, x,y,z [m]");
  app.add_option("--fov", o->fov_deg, "Vertical field of view [deg], [1, 170]")->capture_default_str();
  app.add_option("--width", o->width, "Image width [px], [16, 16384]")->capture_default_str();
  app.add_option("--height", o->height, "Image height [px], [16, 16384]")->capture_default_str();
  app.add_option("--exr", o->exr, "Write luminance (Y, cd/m²) and linear RGB to this OpenEXR file");
  app.add_option("--png", o->png, "Write the tone-mapped (or false-colour) image to this PNG file");
  app.add_option("--shadow", o->shadow,
                 "Sun shadows: rays (per pixel, --shadow-rays over the sun's disc), map (shadow map), vertex "
                 "(per-vertex rays), off")
      ->capture_default_str();
  app.add_option("--shadow-rays", o->shadow_rays, "Rays per pixel over the sun's disc for --shadow rays, [1, 4096]")
      ->capture_default_str();
  app.add_option("--shadow-map-size", o->shadow_map_size, "Shadow map texels per side, [64, 8192]")
      ->capture_default_str();
  app.add_option("--penumbra", o->penumbra, "Sun shadow-map penumbra: physical (from the sun's angular size, PCSS), fixed (3×3 PCF)")
      ->check(CLI::IsMember({"physical", "fixed"}))->capture_default_str();
  app.add_option("--tone", o->tone, "Tone operator: exposure, reinhard, ward, tumblin-rushmeier")->capture_default_str();
  app.add_option("--ev", o->ev100, "Exposure value at ISO 100 for --tone exposure [EV], [-20, 40] "
                                   "(default: metered from the image)");
  app.add_option("--display-max", o->display_max_cd_m2, "Display maximum luminance for ward/tumblin-rushmeier "
                                                        "[cd/m²], [1, 10000]")
      ->capture_default_str();
  app.add_flag("--false-colour", o->false_colour, "PNG in false colour of luminance with a legend");
  app.add_option("--fc-min", o->fc_min, "False-colour minimum [cd/m²], > 0 for log (default: max/1000 or 0)");
  app.add_option("--fc-max", o->fc_max, "False-colour maximum [cd/m²] (default: image maximum)");
  app.add_option("--fc-scale", o->fc_scale, "False-colour scale: log or linear")->capture_default_str();
  app.add_option("--fc-bands", o->fc_bands, "False-colour bands, 0 = continuous, [2, 64]")->capture_default_str();
  app.add_flag("--no-sky", o->no_sky, "Black background instead of the sky (the lighting is unchanged)");
  app.add_flag("--no-pane-reflection", o->no_pane_reflection,
               "Glass panes show only what lies behind them (× τ(θ)), not R(θ) × the sky in the mirror direction");
  app.add_flag("--reference", o->reference,
               "Trace the image per pixel with the brute-force path tracer (CPU, no GL; --paths per surface pixel) "
               "instead of the PRT renderer, into the same --exr/--png");
  app.add_option("--paths", o->paths, "Reference paths per surface pixel [1, 1e8]")->capture_default_str();
  app.add_option("--reference-bounces", o->reference_bounces, "Reflections per reference path [0, 1000]")
      ->capture_default_str();
  app.add_option("--compare", o->compare,
                 "Print the luminance error of this PRT render against a --reference EXR of the same camera and size "
                 "(bias, mean and RMS relative error over the surface pixels, overall and per material)");
  app.add_option("--compare-png", o->compare_png, "With --compare: write a false-colour map of L / L_ref");
  app.add_flag("--quiet", o->quiet, "No progress messages on stderr");
  o->sky.add_to(app, "cie:12");
  o->sun.add_to(app);
  return [o]() {
    o->command_line = apps::command_line();
    return run(*o);
  };
}

const apps::CommandRegistration kRegistration{
    "render", "Render a scene under a physical sky and sun (headless OpenGL PRT) to EXR (cd/m²) and PNG",
    &setup_render};

}  // namespace
