// The OpenGL 3.3 core functions the renderer uses, loaded through a getProcAddress callback so that
// one renderer runs in a QOpenGLWidget (QOpenGLContext::getProcAddress) and in an OSMesa context
// (OSMesaGetProcAddress) in the same binary. Never call gl* symbols directly: libOSMesa and the
// system GL export the same names (docs/architecture.md, "One renderer").
#pragma once
#include <GL/glcorearb.h>

#include <functional>
#include <string>

namespace render {

// OpenGL 1.1 entry points, typed here: when Qt's headers include GL/gl.h first, glcorearb.h
// skips its own 1.1 typedefs.
using PillarDrawArrays = void(APIENTRYP)(GLenum mode, GLint first, GLsizei count);
using PillarGenTextures = void(APIENTRYP)(GLsizei n, GLuint* textures);
using PillarBindTexture = void(APIENTRYP)(GLenum target, GLuint texture);
using PillarDeleteTextures = void(APIENTRYP)(GLsizei n, const GLuint* textures);

#define PILLAR_GL_FUNCTIONS(X)                                                                 \
  X(PFNGLGETSTRINGPROC, GetString)                                                             \
  X(PFNGLGETERRORPROC, GetError)                                                               \
  X(PFNGLVIEWPORTPROC, Viewport)                                                               \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                                           \
  X(PFNGLCLEARPROC, Clear)                                                                     \
  X(PFNGLENABLEPROC, Enable)                                                                   \
  X(PFNGLDISABLEPROC, Disable)                                                                 \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                                                             \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                                             \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                                           \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                                           \
  X(PFNGLBUFFERDATAPROC, BufferData)                                                           \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                                                     \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                                     \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                                 \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                                 \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                                           \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                                         \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                                 \
  X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)                                         \
  X(PFNGLCREATESHADERPROC, CreateShader)                                                       \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                                       \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                                     \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                                         \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                               \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                                       \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                                     \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                                       \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                                         \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                                       \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                             \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                                           \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                                     \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                                           \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                                             \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                                             \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                                             \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                                             \
  X(PillarDrawArrays, DrawArrays)                                                           \
  X(PFNGLDRAWARRAYSINSTANCEDPROC, DrawArraysInstanced)                                         \
  X(PillarGenTextures, GenTextures)                                                         \
  X(PillarBindTexture, BindTexture)                                                         \
  X(PillarDeleteTextures, DeleteTextures)                                                   \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                                           \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                                     \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                                     \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                                           \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                                         \
  X(PFNGLFINISHPROC, Finish)

struct GlApi {
#define PILLAR_GL_MEMBER(type, name) type name = nullptr;
  PILLAR_GL_FUNCTIONS(PILLAR_GL_MEMBER)
#undef PILLAR_GL_MEMBER
  // Loads every function; false with the missing one's name in `error`.
  bool load(const std::function<void*(const char*)>& get_proc_address, std::string* error);
};

}  // namespace render
