// `daylight view`: an interactive window (GLFW) on the OpenGL PRT renderer. Orbit camera; keys move the
// time of day and the date, change the sky model and the tone operator, toggle sun shadows,
// interreflection and false colour; an overlay shows date, time, sun altitude/azimuth, sky model and
// frame time. Only what changed is recomputed: the sun, the sky and its SH projection when the time or
// sky changes (plus per-vertex sun visibility/bounce when those are in use); nothing when only the camera
// moves. `--frames N` renders N frames (advancing the time by --time-step each) and exits, for tests
// under `xvfb-run -a`.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "apps/command.hpp"
#include "apps/image_io.hpp"
#include "apps/sky_options.hpp"
#include "daylight/error.hpp"
#include "daylight/sky.hpp"
#include "daylight/time.hpp"
#include "gl_prt_scene.hpp"
#include "render/false_colour.hpp"
#include "render/gl/context.hpp"
#include "render/gl/renderer.hpp"
#include "render/gl/sky_lighting.hpp"
#include "render/text.hpp"
#include "render/tone.hpp"

namespace {

const char* const kHelp =
    "mouse drag: orbit | wheel: zoom | W/A/S/D, Q/E: move target | Left/Right: time -/+ 15 min (Shift: 1 h) | "
    "Up/Down: date +/- 1 day (Shift: 30 days) | K: sky model | T: tone operator | F: false colour | "
    "H: shadow map/vertex/off | I: interreflection | Esc: quit";

// The skies K cycles through; "perez" only when the options give one (it needs --dni/--dhi).
const std::vector<std::string>& sky_names(bool with_perez) {
  static const auto make = [](bool perez) {
    std::vector<std::string> n;
    for (int t = 1; t <= 15; ++t) n.push_back("cie:" + std::to_string(t));
    for (const char* s : {"cie-overcast", "cie-clear", "cie-clear-turbid", "intermediate", "partly-overcast", "uniform"})
      n.push_back(s);
    if (perez) n.push_back("perez");
    return n;
  };
  static const std::vector<std::string> without = make(false), with = make(true);
  return with_perez ? with : without;
}

struct Options {
  apps::glprt::PrtSceneOptions scene;
  apps::SkyOptions sky;
  apps::SunOptions sun;
  int width = 1280, height = 720;
  double fov_deg = 50.0;
  std::string tone = "reinhard";
  std::string penumbra = "physical";
  int frames = 0;
  std::string time_step = "15min";
  std::string screenshot;
};

struct Viewer {
  Options* o = nullptr;
  apps::glprt::PrtScene* scene = nullptr;
  render::gl::Renderer* renderer = nullptr;
  render::gl::LightingUpdater* updater = nullptr;
  // state
  double jd_ut = 0.0;
  int utc_offset_min = 0;
  bool has_place = false;
  double alt_deg = 45.0, az_deg = 180.0;  // when no place/time was given
  std::size_t sky_index = 0;
  render::ToneOperator tone = render::ToneOperator::Reinhard;
  bool false_colour = false;
  render::gl::SunShadow shadow = render::gl::SunShadow::ShadowMap;
  bool interreflection = true;
  // camera (orbit about target)
  dl::Vec3 target{0.0};
  double distance = 10.0, yaw_rad = 0.0, pitch_rad = 0.4;
  double last_x = 0.0, last_y = 0.0;
  bool dragging = false;
  // what changed
  bool lighting_dirty = true, scene_dirty = false, tone_dirty = true, redraw = true;
  std::optional<dl::Sky> sky;
  std::optional<dl::SkySpec> base_spec;  // the options' sky, built once (an hdr: map is read once)
  std::optional<dl::SkySeries> series;  // Dv/Lz tabulated per sky model: a frame's Sky costs µs
  std::size_t series_sky_index = static_cast<std::size_t>(-1);
  std::optional<apps::ResolvedSun> sun;
  render::ToneCurve curve;
  double frame_ms = 0.0, update_ms = 0.0;
  std::string error;  // last error of an update (shown in the overlay)
};

dl::Vec3 camera_position(const Viewer& v) {
  const dl::Vec3 dir{std::cos(v.pitch_rad) * std::sin(v.yaw_rad), std::cos(v.pitch_rad) * std::cos(v.yaw_rad),
                     std::sin(v.pitch_rad)};
  return v.target + v.distance * dir;
}

void update_lighting(Viewer& v) {
  const auto t0 = std::chrono::steady_clock::now();
  dl::SkySpec spec = *v.base_spec;
  const bool map = spec.model == dl::SkyModelKind::Tabulated;  // K does not cycle an hdr: sky
  if (!map) dl::parse_sky_model_name(sky_names(v.o->sky.sky == "perez")[v.sky_index], spec.model, spec.cie_type);
  if (!map && spec.cie_type == 0) spec.cie_type = 12;
  if (v.has_place) {
    v.sun = apps::resolve_sun_at(v.o->sun, dl::Instant::from_jd_ut(v.jd_ut, v.o->sun.delta_t_s), v.utc_offset_min);
  } else {
    apps::ResolvedSun s;
    s.angles = {dl::deg_to_rad(v.alt_deg), dl::deg_to_rad(v.az_deg)};
    v.sun = s;
  }
  if (!v.series || v.series_sky_index != v.sky_index) {  // a new model: one table (~0.2 s), then µs per frame
    v.series.emplace(spec);
    v.series_sky_index = v.sky_index;
  }
  v.sky.emplace(v.series->at(v.sun->angles, v.sun->earth_sun_distance_au, v.sun->angular_radius_rad));
  v.renderer->set_lighting(v.updater->update(*v.sky));
  const bool need_vis = v.shadow == render::gl::SunShadow::PerVertex;
  if (need_vis || v.scene->has_bounce()) {
    v.scene->update_sun(*v.sky, need_vis, v.scene->has_bounce());
    if (need_vis) v.renderer->update_sun_visibility(v.scene->sun_visibility, v.scene->back_sun_visibility);
    if (v.scene->has_bounce()) v.renderer->update_sun_bounce(v.scene->sun_bounce, v.scene->back_sun_bounce);
  }
  v.update_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  v.lighting_dirty = false;
  v.tone_dirty = true;
}

void on_key(GLFWwindow* w, int key, int, int action, int mods) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  auto& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  const bool shift = (mods & GLFW_MOD_SHIFT) != 0;
  const double step_m = 0.05 * v.distance;
  const dl::Vec3 fwd{std::sin(v.yaw_rad), std::cos(v.yaw_rad), 0.0};
  const dl::Vec3 right{fwd.y, -fwd.x, 0.0};
  switch (key) {
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, GLFW_TRUE); break;
    case GLFW_KEY_LEFT:
    case GLFW_KEY_RIGHT: {
      const double sign = key == GLFW_KEY_RIGHT ? 1.0 : -1.0;
      if (v.has_place) v.jd_ut += sign * (shift ? 60.0 : 15.0) / 1440.0;
      else v.az_deg = std::fmod(v.az_deg + sign * (shift ? 20.0 : 5.0) + 360.0, 360.0);
      v.lighting_dirty = true;
      break;
    }
    case GLFW_KEY_UP:
    case GLFW_KEY_DOWN: {
      const double sign = key == GLFW_KEY_UP ? 1.0 : -1.0;
      if (v.has_place) v.jd_ut += sign * (shift ? 30.0 : 1.0);
      else v.alt_deg = std::clamp(v.alt_deg + sign * (shift ? 10.0 : 2.0), -10.0, 90.0);
      v.lighting_dirty = true;
      break;
    }
    case GLFW_KEY_K: {
      const std::size_t n = sky_names(v.o->sky.sky == "perez").size();
      v.sky_index = (v.sky_index + (shift ? n - 1 : 1)) % n;
      v.lighting_dirty = true;
      break;
    }
    case GLFW_KEY_T: v.tone = static_cast<render::ToneOperator>((static_cast<int>(v.tone) + 1) % 4); v.tone_dirty = true; break;
    case GLFW_KEY_F: v.false_colour = !v.false_colour; v.tone_dirty = true; break;
    case GLFW_KEY_H:
      v.shadow = v.shadow == render::gl::SunShadow::ShadowMap ? render::gl::SunShadow::PerVertex
                 : v.shadow == render::gl::SunShadow::PerVertex ? render::gl::SunShadow::Off
                                                                  : render::gl::SunShadow::ShadowMap;
      v.lighting_dirty = true;
      break;
    case GLFW_KEY_I: v.interreflection = !v.interreflection; v.scene_dirty = true; v.lighting_dirty = true; break;
    case GLFW_KEY_W: v.target += step_m * fwd; break;
    case GLFW_KEY_S: v.target -= step_m * fwd; break;
    case GLFW_KEY_D: v.target += step_m * right; break;
    case GLFW_KEY_A: v.target -= step_m * right; break;
    case GLFW_KEY_E: v.target.z += step_m; break;
    case GLFW_KEY_Q: v.target.z -= step_m; break;
    default: return;
  }
  v.redraw = true;
}

void on_mouse_button(GLFWwindow* w, int button, int action, int) {
  auto& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  if (button == GLFW_MOUSE_BUTTON_LEFT) {
    v.dragging = action == GLFW_PRESS;
    glfwGetCursorPos(w, &v.last_x, &v.last_y);
  }
}

void on_cursor(GLFWwindow* w, double x, double y) {
  auto& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  if (!v.dragging) return;
  v.yaw_rad += 0.005 * (x - v.last_x);
  v.pitch_rad = std::clamp(v.pitch_rad + 0.005 * (y - v.last_y), -1.5, 1.5);
  v.last_x = x;
  v.last_y = y;
  v.redraw = true;
}

void on_scroll(GLFWwindow* w, double, double dy) {
  auto& v = *static_cast<Viewer*>(glfwGetWindowUserPointer(w));
  v.distance = std::clamp(v.distance * std::pow(0.9, dy), 0.05, 1e6);
  v.redraw = true;
}

std::string overlay_text(const Viewer& v) {
  char buf[512];
  const std::string when = v.has_place ? dl::format_iso8601(v.jd_ut, v.utc_offset_min) : std::string("(sun angles given)");
  const char* shadow = v.shadow == render::gl::SunShadow::ShadowMap ? "map"
                       : v.shadow == render::gl::SunShadow::PerVertex ? "vertex" : "off";
  std::snprintf(buf, sizeof buf,
                "%s  sun alt %.2f az %.2f deg\nsky %s  Lz %.0f cd/m2  Evn %.0f lx\n%s  shadow %s  interreflection %s\n"
                "frame %.1f ms  update %.2f ms",
                when.c_str(), dl::rad_to_deg(v.sun->angles.altitude_rad), dl::rad_to_deg(v.sun->angles.azimuth_rad),
                v.sky->model_name().c_str(), v.sky->zenith_luminance_cd_m2(), v.sky->sun_normal_illuminance_lx(),
                v.false_colour ? "false colour (cd/m2)" : ("tone " + std::string(render::to_string(v.tone))).c_str(),
                shadow, v.interreflection ? "on" : "off", v.frame_ms, v.update_ms);
  std::string s = buf;
  if (!v.error.empty()) s += "\n" + v.error;
  return s;
}

// Draws the overlay text into the default framebuffer's top-left corner (CPU text → texture → blit).
class Overlay {
 public:
  explicit Overlay(const render::gl::Functions& gl) : m_gl(gl) {}
  ~Overlay() {
    if (m_fbo) m_gl.DeleteFramebuffers(1, &m_fbo);
    if (m_tex) m_gl.DeleteTextures(1, &m_tex);
  }
  void draw(const std::string& text, int fb_width, int fb_height) {
    const render::TextSize size = render::measure_text(text, 1);
    const int w = std::min(size.width + 8, fb_width), h = std::min(size.height + 8, fb_height);
    if (w <= 0 || h <= 0) return;
    render::Image8 img(w, h);
    render::draw_text_boxed(img, 0, 0, text, render::Rgb8{255, 255, 255}, render::Rgb8{0, 0, 0}, 1);
    std::vector<unsigned char> rgba(static_cast<std::size_t>(w) * h * 4);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const render::Rgb8 c = img.at(x, h - 1 - y);  // GL rows bottom-up
        unsigned char* p = &rgba[(static_cast<std::size_t>(y) * w + x) * 4];
        p[0] = c.r; p[1] = c.g; p[2] = c.b; p[3] = 255;
      }
    if (w != m_w || h != m_h) {
      if (m_fbo) m_gl.DeleteFramebuffers(1, &m_fbo);
      if (m_tex) m_gl.DeleteTextures(1, &m_tex);
      m_gl.CreateTextures(GL_TEXTURE_2D, 1, &m_tex);
      m_gl.TextureStorage2D(m_tex, 1, GL_RGBA8, w, h);
      m_gl.CreateFramebuffers(1, &m_fbo);
      m_gl.NamedFramebufferTexture(m_fbo, GL_COLOR_ATTACHMENT0, m_tex, 0);
      m_gl.NamedFramebufferReadBuffer(m_fbo, GL_COLOR_ATTACHMENT0);
      m_w = w;
      m_h = h;
    }
    m_gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    m_gl.TextureSubImage2D(m_tex, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    m_gl.BlitNamedFramebuffer(m_fbo, 0, 0, 0, w, h, 0, fb_height - h, w, fb_height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }

 private:
  const render::gl::Functions& m_gl;
  GLuint m_tex = 0, m_fbo = 0;
  int m_w = 0, m_h = 0;
};

int run(Options& o) {
  dl::require_in_range("--width", o.width, 64, 16384, "px");
  dl::require_in_range("--height", o.height, 64, 16384, "px");
  dl::require_in_range("--fov", o.fov_deg, 1.0, 170.0, "deg");
  dl::require_in_range("--frames", o.frames, 0, 100000);
  const double step_s = apps::parse_duration_s(o.time_step, "--time-step");
  o.scene.validate();
  Viewer v;
  v.o = &o;
  v.tone = render::parse_tone_operator(o.tone);
  {
    v.base_spec = o.sky.spec();  // validates the sky options
    const dl::SkySpec& spec = *v.base_spec;
    const std::string name = dl::sky_model_name(spec.model, spec.cie_type);
    const auto& names = sky_names(spec.model == dl::SkyModelKind::Perez);
    const auto it = std::find(names.begin(), names.end(), name);
    v.sky_index = it == names.end() ? 11 : static_cast<std::size_t>(it - names.begin());
  }
  const apps::ResolvedSun sun0 = apps::resolve_sky_sun(*v.base_spec, o.sky, o.sun);
  v.has_place = sun0.position.has_value();
  if (v.has_place) {
    v.jd_ut = sun0.instant->jd_ut;
    v.utc_offset_min = sun0.utc_offset_min;
  } else {
    v.alt_deg = dl::rad_to_deg(sun0.angles.altitude_rad);
    v.az_deg = dl::rad_to_deg(sun0.angles.azimuth_rad);
  }

  render::gl::set_malloc_tunables_for_llvmpipe();
  render::gl::WindowOptions wo;
  wo.width = o.width;
  wo.height = o.height;
  wo.title = "daylight view";
  wo.vsync = o.frames == 0;
  render::gl::WindowContext window(wo);  // throws ContextError with a clear reason without a display

  apps::glprt::PrtScene scene;
  std::cerr << "daylight view: precomputing transfer of " << o.scene.scene << " ...\n";
  scene.prepare(o.scene, {}, true);
  std::cerr << "daylight view: " << scene.summary << " (" << scene.precompute_wall_s << " s)\n" << kHelp << "\n";
  int fb_w = 0, fb_h = 0;
  window.framebuffer_size(fb_w, fb_h);
  render::gl::Renderer renderer(window, std::max(fb_w, 1), std::max(fb_h, 1));
  renderer.set_scene(scene.buffers());
  render::gl::LightingUpdater updater(scene.bands);
  v.scene = &scene;
  v.renderer = &renderer;
  v.updater = &updater;
  const render::gl::Camera framing =
      render::gl::frame_bounds(render::gl::focus_bounds_of(scene.positions), static_cast<double>(fb_w) / std::max(fb_h, 1), dl::deg_to_rad(o.fov_deg));
  v.target = framing.target;
  const dl::Vec3 offset = framing.position - framing.target;
  v.distance = glm::length(offset);
  v.yaw_rad = std::atan2(offset.x, offset.y);
  v.pitch_rad = std::asin(offset.z / v.distance);
  Overlay overlay(window.gl());

  glfwSetWindowUserPointer(window.window(), &v);
  glfwSetKeyCallback(window.window(), &on_key);
  glfwSetMouseButtonCallback(window.window(), &on_mouse_button);
  glfwSetCursorPosCallback(window.window(), &on_cursor);
  glfwSetScrollCallback(window.window(), &on_scroll);

  int frame = 0;
  auto last_stats = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  while (!window.should_close()) {
    window.framebuffer_size(fb_w, fb_h);
    if (fb_w > 0 && fb_h > 0 && (fb_w != renderer.width() || fb_h != renderer.height())) {
      renderer.resize(fb_w, fb_h);
      v.redraw = true;
    }
    try {
      if (v.scene_dirty) {
        renderer.set_scene(scene.buffers(!v.interreflection));
        v.scene_dirty = false;
      }
      if (v.lighting_dirty) update_lighting(v);
      v.error.clear();
    } catch (const std::exception& e) {
      v.error = e.what();  // e.g. a date outside the sun algorithm's range: keep the last good lighting
      v.lighting_dirty = false;
    }
    render::gl::RenderSettings rs;
    rs.sun_shadow = v.shadow;
    if (o.penumbra == "fixed") rs.sun_penumbra = render::gl::SunPenumbra::Fixed;
    rs.sun_bounce = v.interreflection && scene.has_bounce();
    renderer.set_settings(rs);
    if (v.redraw || v.tone_dirty || o.frames > 0) {
      const auto t0 = std::chrono::steady_clock::now();
      render::gl::Camera cam;
      cam.position = camera_position(v);
      cam.target = v.target;
      cam.vertical_fov_rad = dl::deg_to_rad(o.fov_deg);
      renderer.render(cam);
      const auto now = std::chrono::steady_clock::now();
      if (v.tone_dirty || now - last_stats > std::chrono::milliseconds(500)) {
        // Image statistics for the tone curve: a read-back, so at most twice a second.
        const render::ImageRgbF hdr = renderer.read_rgb();
        render::ToneSettings ts;
        ts.op = v.tone;
        v.curve = render::resolve_tone_curve(ts, render::compute_luminance_stats(hdr));
        last_stats = now;
        v.tone_dirty = false;
      }
      render::FalseColourSpec fc;  // log scale over three decades below 10 Lz
      fc.quantity = render::PhotometricQuantity::Luminance;
      fc.scale = render::FalseColourScale::Log;
      fc.max_value = std::max(10.0, 10.0 * (v.sky ? v.sky->zenith_luminance_cd_m2() : 1.0));
      fc.min_value = fc.max_value * 1e-3;
      const render::gl::ToneShader shader =
          v.false_colour ? render::gl::false_colour_shader(fc) : render::gl::tone_shader(v.curve);
      renderer.tone_map(shader, false, 0);
      if (v.sky) overlay.draw(overlay_text(v), fb_w, fb_h);
      if (!o.screenshot.empty() && o.frames > 0 && frame + 1 == o.frames) {
        // What the window shows (overlay included): the back buffer before the swap.
        const render::gl::Functions& gl = window.gl();
        std::vector<unsigned char> rgba(static_cast<std::size_t>(fb_w) * fb_h * 4);
        gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
        gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
        gl.ReadPixels(0, 0, fb_w, fb_h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        render::Image8 shot(fb_w, fb_h);
        for (int y = 0; y < fb_h; ++y)
          for (int x = 0; x < fb_w; ++x) {
            const unsigned char* p = &rgba[(static_cast<std::size_t>(y) * fb_w + x) * 4];
            shot.at(x, fb_h - 1 - y) = render::Rgb8{p[0], p[1], p[2]};
          }
        apps::write_png(o.screenshot, v.false_colour ? render::with_legend(shot, fc) : shot);
      }
      window.swap_buffers();
      v.frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      window.set_title("daylight view — " + std::string(v.sky ? v.sky->model_name() : "") + " — " +
                       (v.has_place ? dl::format_iso8601(v.jd_ut, v.utc_offset_min) : std::string()));
      v.redraw = false;
      ++frame;
      if (o.frames > 0) {
        const std::string text = v.sky ? overlay_text(v) : std::string();
        std::cout << "frame " << frame << " " << text.substr(0, text.find('\n')) << " frame_ms " << v.frame_ms << "\n";
        if (frame >= o.frames) break;
        if (v.has_place) v.jd_ut += step_s / 86400.0;
        else v.az_deg = std::fmod(v.az_deg + 5.0, 360.0);
        v.lighting_dirty = true;
      }
    }
    if (o.frames > 0) glfwPollEvents();
    else glfwWaitEventsTimeout(0.1);
  }
  return 0;
}

apps::CommandRun setup_view(CLI::App& app) {
  auto o = std::make_shared<Options>();
  o->scene.add_to(app);
  app.add_option("--width", o->width, "Window width [px], [64, 16384]")->capture_default_str();
  app.add_option("--height", o->height, "Window height [px], [64, 16384]")->capture_default_str();
  app.add_option("--fov", o->fov_deg, "Vertical field of view [deg], [1, 170]")->capture_default_str();
  app.add_option("--tone", o->tone, "Initial tone operator: exposure, reinhard, ward, tumblin-rushmeier")
      ->capture_default_str();
  app.add_option("--penumbra", o->penumbra, "Sun shadow-map penumbra: physical (from the sun's angular size, PCSS), fixed (3×3 PCF)")
      ->check(CLI::IsMember({"physical", "fixed"}))->capture_default_str();
  app.add_option("--frames", o->frames, "Render this many frames (time advancing by --time-step) and exit; "
                                        "0 = interactive, [0, 100000]")
      ->capture_default_str();
  app.add_option("--time-step", o->time_step, "Time advance per frame with --frames (s, min, h, d)")->capture_default_str();
  app.add_option("--screenshot", o->screenshot, "With --frames: write the last frame as shown (overlay included) to this PNG");
  o->sky.add_to(app, "cie:12");
  o->sun.add_to(app);
  app.footer(std::string("Keys: ") + kHelp + "\nNeeds a display (X11/Wayland); headless: xvfb-run -a daylight view ..., "
             "or use `daylight render`.");
  return [o]() { return run(*o); };
}

const apps::CommandRegistration kRegistration{
    "view", "Interactive window: scene under a moving sun and sky (OpenGL PRT), orbit camera, time/sky/tone keys",
    &setup_view};

}  // namespace
