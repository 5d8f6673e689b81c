// `daylight render`: a scene lit by a physical sky and sun, rendered headless with the OpenGL PRT renderer
// (render/gl) into an EXR of absolute luminance (cd/m², plus linear RGB) and/or a tone-mapped or
// false-colour PNG. The precomputation (per-vertex transfer, sun visibility and bounce) is in
// gl_prt_scene.hpp; the physics in daylight/*.hpp; tone reproduction in render/tone.hpp.

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/command.hpp"
#include "apps/image_io.hpp"
#include "apps/sky_options.hpp"
#include "daylight/error.hpp"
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
  std::string shadow = "map";
  int shadow_map_size = 2048;
  std::string tone = "reinhard";
  std::optional<double> ev100;
  double display_max_cd_m2 = 100.0;
  bool false_colour = false;
  double fc_min = 0.0, fc_max = 0.0;
  std::string fc_scale = "log";
  int fc_bands = 0;
  bool no_sky = false;
  bool no_pane_reflection = false;
  bool quiet = false;
  std::string command_line;
};

render::gl::SunShadow parse_shadow(const std::string& s) {
  if (s == "map") return render::gl::SunShadow::ShadowMap;
  if (s == "vertex") return render::gl::SunShadow::PerVertex;
  if (s == "off") return render::gl::SunShadow::Off;
  throw dl::InvalidArgument("--shadow = '" + s + "' is not one of map, vertex, off");
}

int run(Options& o) {
  if (o.exr.empty() && o.png.empty()) throw dl::InvalidArgument("give --exr FILE and/or --png FILE");
  dl::require_in_range("--width", o.width, 16, 16384, "px");
  dl::require_in_range("--height", o.height, 16, 16384, "px");
  dl::require_in_range("--fov", o.fov_deg, 1.0, 170.0, "deg");
  dl::require_in_range("--shadow-map-size", o.shadow_map_size, 64, 8192, "texels");
  const render::gl::SunShadow shadow = parse_shadow(o.shadow);
  const render::ToneOperator op = render::parse_tone_operator(o.tone);
  if (o.ev100) dl::require_in_range("--ev", *o.ev100, -20.0, 40.0, "EV");
  dl::require_in_range("--display-max", o.display_max_cd_m2, 1.0, 1e4, "cd/m2");
  if ((o.camera_position.empty()) != (o.camera_target.empty()))
    throw dl::InvalidArgument("--camera-position and --camera-target go together");
  const dl::SkySpec spec = o.sky.spec();
  const apps::ResolvedSun sun = apps::resolve_sun(o.sun);
  const dl::Sky sky(spec, sun.angles, sun.earth_sun_distance_au, sun.angular_radius_rad);
  o.scene.validate();

  // The GL context first: fail fast (and clearly) where there is none, before minutes of precomputation.
  render::gl::set_malloc_tunables_for_llvmpipe();
  render::gl::HeadlessContext context;

  apps::glprt::PrtScene scene;
  if (!o.quiet) std::cerr << "daylight render: precomputing transfer of " << o.scene.scene << " ...\n";
  o.scene.quiet = o.quiet;
  scene.prepare(o.scene);
  scene.update_sun(sky, shadow == render::gl::SunShadow::PerVertex, scene.has_bounce());
  if (!o.quiet) std::cerr << "daylight render: " << scene.summary << " (" << scene.precompute_wall_s << " s)\n";

  render::gl::Renderer renderer(context, o.width, o.height);
  renderer.set_scene(scene.buffers());
  render::gl::LightingUpdater updater(scene.bands);
  renderer.set_lighting(updater.update(sky));
  render::gl::RenderSettings settings;
  settings.sun_shadow = shadow;
  settings.shadow_map_size = o.shadow_map_size;
  settings.sun_bounce = scene.has_bounce();
  settings.draw_sky = !o.no_sky;
  settings.pane_reflection = !o.no_pane_reflection;
  renderer.set_settings(settings);
  render::gl::Camera camera;
  if (!o.camera_position.empty()) {
    camera.position = apps::glprt::parse_vec3(o.camera_position, "--camera-position");
    camera.target = apps::glprt::parse_vec3(o.camera_target, "--camera-target");
    if (glm::length(camera.target - camera.position) <= 0.0)
      throw dl::InvalidArgument("--camera-target must differ from --camera-position");
    camera.vertical_fov_rad = dl::deg_to_rad(o.fov_deg);
  } else {
    camera = render::gl::frame_bounds(render::gl::focus_bounds_of(scene.positions), static_cast<double>(o.width) / o.height,
                                      dl::deg_to_rad(o.fov_deg));
  }
  renderer.render(camera);
  const render::ImageRgbF rgb = renderer.read_rgb();
  const render::ImageF luminance = renderer.read_luminance();

  apps::RenderMetadata meta;
  meta.sun_altitude_deg = dl::rad_to_deg(sun.angles.altitude_rad);
  meta.sun_azimuth_deg = dl::rad_to_deg(sun.angles.azimuth_rad);
  meta.sky_model = sky.model_name();
  meta.zenith_luminance_cd_m2 = sky.zenith_luminance_cd_m2();
  meta.quantity = "luminance";
  if (sun.position) {
    meta.time_iso8601 = o.sun.time;
    const dl::Location where = o.sun.location();
    meta.latitude_deg = where.latitude_deg;
    meta.longitude_deg = where.longitude_deg;
  }
  meta.command_line = o.command_line;
  apps::ImageAttributes attributes = meta.to_attributes();
  attributes["daylight.sun_normal_illuminance_lx"] = std::to_string(sky.sun_normal_illuminance_lx());
  attributes["daylight.ground_luminance_cd_m2"] = std::to_string(sky.ground_luminance_cd_m2());
  attributes["daylight.sh_bands"] = std::to_string(scene.bands);
  attributes["daylight.sun_shadow"] = o.shadow;
  attributes["daylight.pane_triangles"] = std::to_string(renderer.pane_triangle_count());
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
      render::FalseColourSpec fc;
      fc.quantity = render::PhotometricQuantity::Luminance;
      fc.scale = render::parse_false_colour_scale(o.fc_scale);
      const render::LuminanceStats stats = render::compute_luminance_stats(luminance);
      fc.max_value = o.fc_max > 0.0 ? o.fc_max : std::max(stats.max_cd_m2, 1e-3);
      fc.min_value = o.fc_min > 0.0 ? o.fc_min
                                    : (fc.scale == render::FalseColourScale::Log ? fc.max_value * 1e-3 : 0.0);
      fc.bands = o.fc_bands;
      render::validate(fc);
      renderer.tone_map(render::gl::false_colour_shader(fc));
      image = render::with_legend(renderer.read_display(), fc);
    } else {
      render::ToneSettings ts;
      ts.op = op;
      ts.ev100 = o.ev100;
      ts.display_max_cd_m2 = o.display_max_cd_m2;
      const render::ToneCurve curve = render::resolve_tone_curve(ts, render::compute_luminance_stats(rgb));
      renderer.tone_map(render::gl::tone_shader(curve));
      image = renderer.read_display();
    }
    apps::write_png(o.png, image);
    if (!o.quiet) std::cerr << "daylight render: wrote " << o.png << "\n";
  }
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
  app.add_option("--shadow", o->shadow, "Sun shadows: map (shadow map), vertex (per-vertex rays), off")
      ->capture_default_str();
  app.add_option("--shadow-map-size", o->shadow_map_size, "Shadow map texels per side, [64, 8192]")
      ->capture_default_str();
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
