#pragma once
// The OpenGL 4.5 core entry points the renderer uses, loaded once per context into one table through the
// context's loader (eglGetProcAddress for the headless EGL context, glfwGetProcAddress for a GLFW window),
// so one code path serves both. Types come from Khronos' <GL/glcorearb.h> (no loader library needed).
//
// Usage: `const Functions& gl = context.gl(); gl.Clear(GL_COLOR_BUFFER_BIT);` — the member names are the
// GL names without the `gl` prefix.

#include <string>

#include <GL/glcorearb.h>

namespace render::gl {

/// A function that returns the address of a GL entry point by name (nullptr when unknown).
using ProcLoader = void* (*)(const char* name);

// X(member, PFN type) for every entry point.
#define RENDER_GL_FUNCTIONS(X)                                                                     \
  X(GetString, PFNGLGETSTRINGPROC)                                                                 \
  X(GetStringi, PFNGLGETSTRINGIPROC)                                                               \
  X(GetIntegerv, PFNGLGETINTEGERVPROC)                                                             \
  X(GetError, PFNGLGETERRORPROC)                                                                   \
  X(Enable, PFNGLENABLEPROC)                                                                       \
  X(Disable, PFNGLDISABLEPROC)                                                                     \
  X(Viewport, PFNGLVIEWPORTPROC)                                                                   \
  X(Clear, PFNGLCLEARPROC)                                                                         \
  X(ClearColor, PFNGLCLEARCOLORPROC)                                                               \
  X(ClearDepthf, PFNGLCLEARDEPTHFPROC)                                                             \
  X(ClearNamedFramebufferfv, PFNGLCLEARNAMEDFRAMEBUFFERFVPROC)                                     \
  X(DepthFunc, PFNGLDEPTHFUNCPROC)                                                                 \
  X(DepthMask, PFNGLDEPTHMASKPROC)                                                                 \
  X(ColorMask, PFNGLCOLORMASKPROC)                                                                 \
  X(CullFace, PFNGLCULLFACEPROC)                                                                   \
  X(PolygonOffset, PFNGLPOLYGONOFFSETPROC)                                                         \
  X(BlendFunc, PFNGLBLENDFUNCPROC)                                                                 \
  X(Finish, PFNGLFINISHPROC)                                                                       \
  X(Flush, PFNGLFLUSHPROC)                                                                         \
  X(PixelStorei, PFNGLPIXELSTOREIPROC)                                                             \
  X(ReadPixels, PFNGLREADPIXELSPROC)                                                               \
  X(CreateShader, PFNGLCREATESHADERPROC)                                                           \
  X(ShaderSource, PFNGLSHADERSOURCEPROC)                                                           \
  X(CompileShader, PFNGLCOMPILESHADERPROC)                                                         \
  X(GetShaderiv, PFNGLGETSHADERIVPROC)                                                             \
  X(GetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC)                                                   \
  X(DeleteShader, PFNGLDELETESHADERPROC)                                                           \
  X(CreateProgram, PFNGLCREATEPROGRAMPROC)                                                         \
  X(AttachShader, PFNGLATTACHSHADERPROC)                                                           \
  X(LinkProgram, PFNGLLINKPROGRAMPROC)                                                             \
  X(GetProgramiv, PFNGLGETPROGRAMIVPROC)                                                           \
  X(GetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC)                                                 \
  X(DeleteProgram, PFNGLDELETEPROGRAMPROC)                                                         \
  X(UseProgram, PFNGLUSEPROGRAMPROC)                                                               \
  X(GetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC)                                               \
  X(Uniform1i, PFNGLUNIFORM1IPROC)                                                                 \
  X(Uniform1f, PFNGLUNIFORM1FPROC)                                                                 \
  X(Uniform2f, PFNGLUNIFORM2FPROC)                                                                 \
  X(Uniform3f, PFNGLUNIFORM3FPROC)                                                                 \
  X(Uniform4f, PFNGLUNIFORM4FPROC)                                                                 \
  X(Uniform1fv, PFNGLUNIFORM1FVPROC)                                                               \
  X(UniformMatrix4fv, PFNGLUNIFORMMATRIX4FVPROC)                                                   \
  X(CreateBuffers, PFNGLCREATEBUFFERSPROC)                                                         \
  X(DeleteBuffers, PFNGLDELETEBUFFERSPROC)                                                         \
  X(NamedBufferData, PFNGLNAMEDBUFFERDATAPROC)                                                     \
  X(NamedBufferStorage, PFNGLNAMEDBUFFERSTORAGEPROC)                                               \
  X(NamedBufferSubData, PFNGLNAMEDBUFFERSUBDATAPROC)                                               \
  X(BindBufferBase, PFNGLBINDBUFFERBASEPROC)                                                       \
  X(CreateVertexArrays, PFNGLCREATEVERTEXARRAYSPROC)                                               \
  X(DeleteVertexArrays, PFNGLDELETEVERTEXARRAYSPROC)                                               \
  X(BindVertexArray, PFNGLBINDVERTEXARRAYPROC)                                                     \
  X(VertexArrayElementBuffer, PFNGLVERTEXARRAYELEMENTBUFFERPROC)                                   \
  X(DrawElements, PFNGLDRAWELEMENTSPROC)                                                           \
  X(DrawArrays, PFNGLDRAWARRAYSPROC)                                                               \
  X(CreateTextures, PFNGLCREATETEXTURESPROC)                                                       \
  X(DeleteTextures, PFNGLDELETETEXTURESPROC)                                                       \
  X(TextureStorage2D, PFNGLTEXTURESTORAGE2DPROC)                                                   \
  X(TextureSubImage2D, PFNGLTEXTURESUBIMAGE2DPROC)                                                 \
  X(TextureParameteri, PFNGLTEXTUREPARAMETERIPROC)                                                 \
  X(TextureParameterfv, PFNGLTEXTUREPARAMETERFVPROC)                                               \
  X(BindTextureUnit, PFNGLBINDTEXTUREUNITPROC)                                                     \
  X(CreateSamplers, PFNGLCREATESAMPLERSPROC)                                                       \
  X(DeleteSamplers, PFNGLDELETESAMPLERSPROC)                                                       \
  X(SamplerParameteri, PFNGLSAMPLERPARAMETERIPROC)                                                 \
  X(BindSampler, PFNGLBINDSAMPLERPROC)                                                             \
  X(GetTextureImage, PFNGLGETTEXTUREIMAGEPROC)                                                     \
  X(CreateFramebuffers, PFNGLCREATEFRAMEBUFFERSPROC)                                               \
  X(DeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)                                               \
  X(NamedFramebufferTexture, PFNGLNAMEDFRAMEBUFFERTEXTUREPROC)                                     \
  X(NamedFramebufferDrawBuffer, PFNGLNAMEDFRAMEBUFFERDRAWBUFFERPROC)                               \
  X(NamedFramebufferReadBuffer, PFNGLNAMEDFRAMEBUFFERREADBUFFERPROC)                               \
  X(CheckNamedFramebufferStatus, PFNGLCHECKNAMEDFRAMEBUFFERSTATUSPROC)                             \
  X(BindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                                                     \
  X(BlitNamedFramebuffer, PFNGLBLITNAMEDFRAMEBUFFERPROC)                                           \
  X(CreateQueries, PFNGLCREATEQUERIESPROC)                                                         \
  X(DeleteQueries, PFNGLDELETEQUERIESPROC)                                                         \
  X(QueryCounter, PFNGLQUERYCOUNTERPROC)                                                           \
  X(GetQueryObjectui64v, PFNGLGETQUERYOBJECTUI64VPROC)

/// The loaded entry points. A member is never null after load() succeeds.
struct Functions {
#define RENDER_GL_DECLARE(name, type) type name = nullptr;
  RENDER_GL_FUNCTIONS(RENDER_GL_DECLARE)
#undef RENDER_GL_DECLARE
  /// Optional (GL 4.6 or ARB_polygon_offset_clamp: glPolygonOffsetClamp; EXT_polygon_offset_clamp:
  /// glPolygonOffsetClampEXT): the addresses the loader gives. Loaders may return addresses for names the
  /// driver does not support: use polygon_offset_clamp(), which checks the version and extensions.
  PFNGLPOLYGONOFFSETCLAMPPROC PolygonOffsetClamp = nullptr, PolygonOffsetClampEXT = nullptr;
  /// The entry point that matches what the current context supports, or null (needs the context current).
  PFNGLPOLYGONOFFSETCLAMPPROC polygon_offset_clamp() const;

  /// Loads every entry point through `loader`; returns an empty string on success, else the names of the
  /// entry points the loader did not provide (the table is then unusable).
  std::string load(ProcLoader loader);
};

}  // namespace render::gl
