// `daylight animate` — sun-path renders: frames of a scene over a day through the PRT renderer, headless
// (a PNG sequence with a caption of time and sun angles, an MP4 through ffmpeg when it is installed), a
// stereographic sun-path diagram (sun_path.png) and the frames' sun positions (frames.csv).
//
// Per frame only the lighting changes (DESIGN.md §4): sun position → Sky → SH projection (a few µs) →
// a few hundred bytes uploaded; the transfer is computed once. The sun's visibility (shadow map by
// default) and its interreflected part (one-bounce gather per vertex) are redone per frame.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/command.hpp"
#include "apps/csv.hpp"
#include "apps/file_io.hpp"
#include "apps/image_io.hpp"
#include "apps/progress.hpp"
#include "apps/sky_options.hpp"
#include "apps/sun_path.hpp"
#include "daylight/error.hpp"
#include "daylight/sky.hpp"
#include "daylight/sun.hpp"
#include "daylight/version.hpp"
#include "gl_prt_scene.hpp"
#include "render/gl/context.hpp"
#include "render/gl/renderer.hpp"
#include "render/gl/sky_lighting.hpp"
#include "render/text.hpp"
#include "render/tone.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
  apps::glprt::PrtSceneOptions scene;
  apps::SkyOptions sky;
  apps::SunOptions sun;
  std::string date;               // local day, YYYY-MM-DD
  std::string utc_offset = "+00:00";
  int frames = 24;
  std::string from, to, step;
  std::optional<double> clear_sky_index_per_frame;
  int width = 640, height = 360;
  double fov_deg = 50.0;
  std::string camera_position, camera_target;
  std::string tone = "reinhard";
  std::string penumbra = "physical";
  int fps = 12;
  bool no_video = false;
  std::string out = "out/animate";
  bool quiet = false;
};

// The CIE general sky type for a clear-sky index Kc (Igawa et al. 2004's index: 0 overcast … ≈1 clear).
// A documented heuristic of this project, not a published classification: overcast types at low Kc,
// partly cloudy at medium, clear at high; the zenith luminance then follows Igawa's model at that Kc.
int cie_type_for_clear_sky_index(double Kc) {
  if (Kc < 0.15) return 1;
  if (Kc < 0.30) return 3;
  if (Kc < 0.50) return 7;
  if (Kc < 0.70) return 9;
  if (Kc < 0.90) return 11;
  return 12;
}

std::string caption_of(const std::string& time, const dl::HorizontalAngles& sun, const std::string& sky) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s   sun alt %.1f° az %.1f°   %s", time.c_str(), dl::rad_to_deg(sun.altitude_rad),
                dl::rad_to_deg(sun.azimuth_rad), sky.c_str());
  return buf;
}

bool have_program(const char* name) {
  const std::string cmd = std::string("command -v ") + name + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

int run(Options& o) {
  // ---- Validate before any work -----------------------------------------------------------------------
  dl::require_in_range("--width", o.width, 16, 8192, "px");
  dl::require_in_range("--height", o.height, 16, 8192, "px");
  dl::require_in_range("--fov", o.fov_deg, 1.0, 170.0, "deg");
  dl::require_in_range("--frames", o.frames, 1, 10000);
  dl::require_in_range("--fps", o.fps, 1, 120);
  const render::ToneOperator op = render::parse_tone_operator(o.tone);
  const dl::Location where = o.sun.location();
  (void)o.sun.atmosphere();
  const int offset_min = dl::parse_utc_offset_min(o.utc_offset, "--utc-offset");
  if (o.clear_sky_index_per_frame) dl::require_in_range("--sky-from-clear-sky-index", *o.clear_sky_index_per_frame, 0.0, 1.2);
  dl::SkySpec spec = o.sky.spec();
  std::vector<std::string> times;
  dl::CalendarDate day;
  if (!o.from.empty() || !o.to.empty()) {
    if (o.from.empty() || o.to.empty() || o.step.empty())
      throw dl::InvalidArgument("--from, --to and --step go together");
    times = apps::time_series(o.from, o.to, o.step, 10000);
    const auto c = dl::parse_iso8601(o.from);
    day = {c.year, c.month, c.day};
  } else {
    if (o.date.empty()) throw dl::InvalidArgument("give --date YYYY-MM-DD (sunrise to sunset) or --from/--to/--step");
    const auto c = dl::parse_iso8601(o.date + "T00:00:00" + o.utc_offset);
    day = {c.year, c.month, c.day};
    const double start = dl::local_day_start_jd_ut(day, offset_min);
    const auto ev = dl::sun_events(start, where, o.sun.delta_t_s);
    if (ev.status == dl::DayStatus::PolarNight)
      throw dl::InvalidArgument("the sun does not rise on " + o.date + " at this latitude (polar night): give --from/--to/--step");
    const double rise = ev.sunrise_jd_ut.value_or(start), set = ev.sunset_jd_ut.value_or(start + 1.0);
    for (int k = 0; k < o.frames; ++k) {
      const double f = o.frames == 1 ? 0.5 : static_cast<double>(k) / (o.frames - 1);
      times.push_back(dl::format_iso8601(rise + f * (set - rise), offset_min, 0));
    }
  }
  if ((o.camera_position.empty()) != (o.camera_target.empty()))
    throw dl::InvalidArgument("--camera-position and --camera-target go together");
  o.scene.validate();

  render::gl::set_malloc_tunables_for_llvmpipe();
  render::gl::HeadlessContext context;  // fails here, clearly, where there is no GL

  apps::glprt::PrtScene scene;
  apps::ProgressBar bar("daylight animate: transfer", o.quiet);
  o.scene.quiet = o.quiet;
  scene.prepare(o.scene, [&](double f) { return bar.update(f); });
  bar.finish();
  render::gl::Renderer renderer(context, o.width, o.height);
  renderer.set_scene(scene.buffers());
  render::gl::LightingUpdater updater(scene.bands);
  render::gl::RenderSettings settings;
  settings.sun_shadow = render::gl::SunShadow::ShadowMap;
  if (o.penumbra == "fixed") settings.sun_penumbra = render::gl::SunPenumbra::Fixed;
  settings.sun_bounce = scene.has_bounce();
  renderer.set_settings(settings);
  render::gl::Camera camera;
  if (!o.camera_position.empty()) {
    camera.position = apps::glprt::parse_vec3(o.camera_position, "--camera-position");
    camera.target = apps::glprt::parse_vec3(o.camera_target, "--camera-target");
    camera.vertical_fov_rad = dl::deg_to_rad(o.fov_deg);
  } else {
    camera = render::gl::frame_bounds(render::gl::focus_bounds_of(scene.positions),
                                      static_cast<double>(o.width) / o.height, dl::deg_to_rad(o.fov_deg));
  }

  const fs::path out = o.out;
  if (spec.model == dl::SkyModelKind::Tabulated) {
    // An hdr: map is one instant: every frame's sun (its time's) lights the fixed map with the map's E_vn.
    if (o.clear_sky_index_per_frame) throw dl::InvalidArgument("--sky-from-clear-sky-index does not apply to --sky hdr:");
    apps::check_hdr_sun(spec, o.sky, apps::resolve_sun_at(o.sun, o.sun.instant(times.front()), 0).angles,
                        "the first frame (" + times.front() + ")");
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + out.string() + "': " + ec.message());
  // Dv/Lz tabulated once per sky (dl::SkySeries) when that is cheaper than integrating it per frame.
  constexpr std::size_t kSeriesBreakEven = 181;  // the table's node count at its default 0.5° step
  std::optional<dl::SkySeries> series;
  std::vector<std::vector<std::string>> rows;
  std::vector<dl::HorizontalAngles> marks;
  apps::ProgressBar frames_bar("daylight animate: frames", o.quiet);
  double frame_cpu_s = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const auto civil = dl::parse_iso8601(times[k]);
    const auto sun = apps::resolve_sun_at(o.sun, o.sun.instant(times[k]), civil.utc_offset_min);
    dl::SkySpec frame_spec = spec;
    if (o.clear_sky_index_per_frame) {
      frame_spec.model = dl::SkyModelKind::CieGeneral;
      frame_spec.cie_type = cie_type_for_clear_sky_index(*o.clear_sky_index_per_frame);
      frame_spec.zenith_model = dl::ZenithLuminanceModel::Igawa;
      frame_spec.clear_sky_index = *o.clear_sky_index_per_frame;
    }
    const std::clock_t c0 = std::clock();
    if (!series && times.size() > kSeriesBreakEven) series.emplace(frame_spec);
    const dl::Sky sky = series ? series->at(sun.angles, sun.earth_sun_distance_au, sun.angular_radius_rad)
                               : dl::Sky(frame_spec, sun.angles, sun.earth_sun_distance_au, sun.angular_radius_rad);
    renderer.set_lighting(updater.update(sky));
    frame_cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    scene.update_sun(sky, false, scene.has_bounce());
    if (scene.has_bounce()) renderer.update_sun_bounce(scene.sun_bounce, scene.back_sun_bounce);
    renderer.render(camera);
    render::ToneSettings ts;
    ts.op = op;
    const auto curve = render::resolve_tone_curve(ts, render::compute_luminance_stats(renderer.read_rgb()));
    renderer.tone_map(render::gl::tone_shader(curve));
    render::Image8 img = renderer.read_display();
    const int scale = o.width >= 900 ? 2 : 1;
    render::draw_text_boxed(img, 6, o.height - 6 - render::kGlyphHeight * scale,
                            caption_of(times[k], sun.angles, sky.model_name()), {255, 255, 255}, {0, 0, 0}, scale, 2);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04zu.png", k + 1);
    apps::write_png(out / name, img);
    marks.push_back(sun.angles);
    char alt[32], az[32], lz[32], evn[32];
    std::snprintf(alt, sizeof alt, "%.4f", dl::rad_to_deg(sun.angles.altitude_rad));
    std::snprintf(az, sizeof az, "%.4f", dl::rad_to_deg(sun.angles.azimuth_rad));
    std::snprintf(lz, sizeof lz, "%.2f", sky.zenith_luminance_cd_m2());
    std::snprintf(evn, sizeof evn, "%.1f", sky.sun_normal_illuminance_lx());
    rows.push_back({std::to_string(k + 1), times[k], alt, az, sky.model_name(), lz, evn, name});
    frames_bar.update(static_cast<double>(k + 1) / static_cast<double>(times.size()));
  }
  frames_bar.finish();
  apps::write_file_atomically(out / "frames.csv", [&](std::ostream& f) {
    f << "# daylight animate " << dl::version() << ": " << apps::command_line() << "\n";
    apps::write_csv_row(f, {"frame", "time", "sun_altitude_deg", "sun_azimuth_deg", "sky", "zenith_luminance_cd_m2",
                            "sun_normal_illuminance_lx", "file"});
    for (const auto& r : rows) apps::write_csv_row(f, r);
  });
  apps::SunPathSpec sp;
  sp.location = where;
  sp.day = day;
  sp.utc_offset_min = dl::parse_iso8601(times.front()).utc_offset_min;
  sp.marks = marks;
  sp.current_sun = marks[marks.size() / 2];
  apps::write_png(out / "sun_path.png", apps::render_sun_path_diagram(sp));

  std::string video = "no video (--no-video)";
  if (!o.no_video) {
    if (have_program("ffmpeg")) {
      const fs::path mp4 = out / "animation.mp4";
      const fs::path tmp = apps::temporary_path_for(mp4).string() + ".mp4";
      const std::string cmd = "ffmpeg -loglevel error -y -framerate " + std::to_string(o.fps) + " -i '" +
                              (out / "frame_%04d.png").string() +
                              "' -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p -c:v libx264 '" + tmp.string() + "'";
      if (std::system(cmd.c_str()) == 0) {
        apps::commit_temporary(tmp, mp4);
        video = mp4.string();
      } else {
        fs::remove(tmp, ec);
        video = "ffmpeg failed: no video written";
      }
    } else {
      video = "ffmpeg is not installed (Debian package ffmpeg): no MP4, the PNG frames are all there";
    }
  }
  std::cout << "daylight animate: " << times.size() << " frames " << times.front() << " … " << times.back() << "\n"
            << "  precomputation " << scene.precompute_wall_s << " s wall; sky update + SH projection "
            << 1e3 * frame_cpu_s / static_cast<double>(times.size()) << " ms CPU per frame\n"
            << "  frames: " << (out / "frame_0001.png").string() << " …; " << (out / "frames.csv").string() << "; "
            << (out / "sun_path.png").string() << "\n"
            << "  video: " << video << "\n";
  return 0;
}

apps::CommandRun setup_animate(CLI::App& app) {
  auto o = std::make_shared<Options>();
  o->scene.add_to(app);
  o->sun.add_to(app, /*with_time=*/false, /*with_angles=*/false);
  o->sky.add_to(app, "cie:12");
  app.add_option("--date", o->date, "Local day to animate from sunrise to sunset, YYYY-MM-DD");
  app.add_option("--utc-offset", o->utc_offset, "UTC offset of --date and the captions, ±hh:mm")->capture_default_str();
  app.add_option("--frames", o->frames, "Frames from sunrise to sunset, [1, 10000]")->capture_default_str();
  app.add_option("--from", o->from, "First frame time, ISO 8601 (instead of --date)");
  app.add_option("--to", o->to, "Last frame time, ISO 8601");
  app.add_option("--step", o->step, "Time between frames: 10min, 1h, ...");
  app.add_option("--sky-from-clear-sky-index", o->clear_sky_index_per_frame,
                 "Choose the CIE sky type of every frame from this clear-sky index Kc [0, 1.2] (heuristic "
                 "mapping, see source) with Igawa's zenith luminance");
  app.add_option("--width", o->width, "Frame width [px], [16, 8192]")->capture_default_str();
  app.add_option("--height", o->height, "Frame height [px], [16, 8192]")->capture_default_str();
  app.add_option("--fov", o->fov_deg, "Vertical field of view [deg], [1, 170]")->capture_default_str();
  app.add_option("--camera-position", o->camera_position, "Camera position x,y,z (ENU world, m); default frames the scene");
  app.add_option("--camera-target", o->camera_target, "Camera target x,y,z (ENU world, m)");
  app.add_option("--tone", o->tone, "Tone operator per frame: exposure, reinhard, ward, tumblin-rushmeier")->capture_default_str();
  app.add_option("--penumbra", o->penumbra, "Sun shadow-map penumbra: physical (from the sun's angular size, PCSS), fixed (3×3 PCF)")
      ->check(CLI::IsMember({"physical", "fixed"}))->capture_default_str();
  app.add_option("--fps", o->fps, "Frames per second of the MP4, [1, 120]")->capture_default_str();
  app.add_flag("--no-video", o->no_video, "Do not run ffmpeg even when it is installed");
  app.add_option("--out", o->out, "Output directory (created)")->capture_default_str();
  app.add_flag("--quiet", o->quiet, "No progress bars on stderr");
  return [o] { return run(*o); };
}

const apps::CommandRegistration kRegistration{
    "animate", "Sun-path animation: PNG frames (+ MP4 with ffmpeg), a sun-path diagram and the sun positions",
    &setup_animate};

}  // namespace
