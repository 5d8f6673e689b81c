#include "render/gl/context.hpp"

#include <malloc.h>

#include <cstdlib>
#include <string>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace render::gl {

std::string Functions::load(ProcLoader loader) {
  std::string missing;
#define RENDER_GL_LOAD(name, type)                                          \
  name = reinterpret_cast<type>(loader("gl" #name));                        \
  if (name == nullptr) missing += (missing.empty() ? "gl" : ", gl") + std::string(#name);
  RENDER_GL_FUNCTIONS(RENDER_GL_LOAD)
#undef RENDER_GL_LOAD
  PolygonOffsetClamp = reinterpret_cast<PFNGLPOLYGONOFFSETCLAMPPROC>(loader("glPolygonOffsetClamp"));
  PolygonOffsetClampEXT = reinterpret_cast<PFNGLPOLYGONOFFSETCLAMPPROC>(loader("glPolygonOffsetClampEXT"));
  return missing;
}

PFNGLPOLYGONOFFSETCLAMPPROC Functions::polygon_offset_clamp() const {
  GLint major = 0, minor = 0, count = 0;
  GetIntegerv(GL_MAJOR_VERSION, &major);
  GetIntegerv(GL_MINOR_VERSION, &minor);
  bool core = major > 4 || (major == 4 && minor >= 6), ext = false;
  GetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    const auto* e = reinterpret_cast<const char*>(GetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    if (e == nullptr) continue;
    const std::string name(e);
    core = core || name == "GL_ARB_polygon_offset_clamp";
    ext = ext || name == "GL_EXT_polygon_offset_clamp";
  }
  if (core && PolygonOffsetClamp) return PolygonOffsetClamp;
  if (ext && PolygonOffsetClampEXT) return PolygonOffsetClampEXT;
  return nullptr;
}

void Context::load_functions(ProcLoader loader) {
  const std::string missing = m_gl.load(loader);
  if (!missing.empty()) throw ContextError("OpenGL entry points not available: " + missing);
}

std::string Context::renderer() const {
  const auto* s = reinterpret_cast<const char*>(m_gl.GetString(GL_RENDERER));
  return s ? s : "";
}
std::string Context::version() const {
  const auto* s = reinterpret_cast<const char*>(m_gl.GetString(GL_VERSION));
  return s ? s : "";
}

void set_malloc_tunables_for_llvmpipe() {
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
}

// ---- EGL surfaceless ------------------------------------------------------------------------------
namespace {

void* egl_loader(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

std::string egl_error_text() {
  const EGLint e = eglGetError();
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(e));
  return buf;
}

}  // namespace

HeadlessContext::HeadlessContext() {
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client_ext == nullptr || std::string(client_ext).find("EGL_MESA_platform_surfaceless") == std::string::npos)
    throw ContextError("EGL: EGL_MESA_platform_surfaceless is not supported (no Mesa EGL?)");
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) throw ContextError("EGL: eglGetPlatformDisplayEXT is not available");
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) throw ContextError("EGL: no surfaceless display (" + egl_error_text() + ")");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor))
    throw ContextError("EGL: eglInitialize failed (" + egl_error_text() + ")");
  m_display = display;
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(display);
    throw ContextError("EGL: desktop OpenGL API not available (" + egl_error_text() + ")");
  }
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &n) || n < 1) {
    // Surfaceless contexts need no config (EGL_KHR_no_config_context); fall back to none.
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT) {
    const std::string err = egl_error_text();
    eglTerminate(display);
    throw ContextError("EGL: no OpenGL 4.5 core context (" + err + ")");
  }
  m_context = context;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    const std::string err = egl_error_text();
    eglDestroyContext(display, context);
    eglTerminate(display);
    throw ContextError("EGL: eglMakeCurrent without a surface failed (" + err + ")");
  }
  try {
    load_functions(&egl_loader);
  } catch (...) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
    eglTerminate(display);
    throw;
  }
}

HeadlessContext::~HeadlessContext() {
  if (m_display == nullptr) return;
  eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (m_context) eglDestroyContext(m_display, m_context);
  eglTerminate(m_display);
}

void HeadlessContext::make_current() {
  if (!eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, m_context))
    throw ContextError("EGL: eglMakeCurrent failed (" + egl_error_text() + ")");
}

// ---- GLFW window ----------------------------------------------------------------------------------
namespace {

void* glfw_loader(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

std::string g_glfw_error;
void glfw_error_callback(int code, const char* description) {
  g_glfw_error = "GLFW error " + std::to_string(code) + ": " + (description ? description : "");
}

}  // namespace

WindowContext::WindowContext(const WindowOptions& options) {
  if (options.width < 1 || options.width > 16384 || options.height < 1 || options.height > 16384)
    throw ContextError("window size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                       " is out of range [1, 16384]");
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0'))
    throw ContextError("no display: DISPLAY is not set (run under an X server, e.g. `xvfb-run -a daylight view ...`, "
                       "or use `daylight render` for headless output)");
  glfwSetErrorCallback(&glfw_error_callback);
  if (!glfwInit()) throw ContextError("cannot initialise GLFW: " + g_glfw_error);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
  m_window = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (m_window == nullptr) {
    const std::string err = g_glfw_error;
    glfwTerminate();
    throw ContextError("cannot create an OpenGL 4.5 core window: " + err);
  }
  glfwMakeContextCurrent(m_window);
  glfwSwapInterval(options.vsync ? 1 : 0);
  try {
    load_functions(&glfw_loader);
  } catch (...) {
    glfwDestroyWindow(m_window);
    glfwTerminate();
    throw;
  }
}

WindowContext::~WindowContext() {
  if (m_window) glfwDestroyWindow(m_window);
  glfwTerminate();
}

void WindowContext::make_current() { glfwMakeContextCurrent(m_window); }
bool WindowContext::should_close() const { return glfwWindowShouldClose(m_window) != 0; }
void WindowContext::swap_buffers() { glfwSwapBuffers(m_window); }
void WindowContext::framebuffer_size(int& width, int& height) const {
  glfwGetFramebufferSize(m_window, &width, &height);
}
void WindowContext::set_title(const std::string& title) { glfwSetWindowTitle(m_window, title.c_str()); }

}  // namespace render::gl
