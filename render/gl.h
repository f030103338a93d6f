// The only GL include (STYLE.md §7): OpenGL 3.3 core types and enums from <GL/gl.h>, every
// function called through a pointer loaded from the current context (OSMesa or GLFW/GLX).
#pragma once
#if defined(__gl_h_)
#error "include render/gl.h before any other GL header"
#endif
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

// the functions the renderer uses; glFoo expands to vibrobed_glFoo (a pointer), as glad does,
// so the same binary works under libOSMesa and glvnd's libGL without linking either for GL calls.
#define VIBROBED_GL_FUNCTIONS(X)                                                                      \
  X(glActiveTexture) X(glAttachShader) X(glBindBuffer) X(glBindFramebuffer) X(glBindRenderbuffer)    \
  X(glBindTexture) X(glBindVertexArray) X(glBlendFunc) X(glBufferData) X(glCheckFramebufferStatus)   \
  X(glClear) X(glClearColor) X(glCompileShader) X(glCreateProgram) X(glCreateShader)                 \
  X(glDeleteBuffers) X(glDeleteFramebuffers) X(glDeleteProgram) X(glDeleteRenderbuffers)             \
  X(glDeleteShader) X(glDeleteTextures) X(glDeleteVertexArrays) X(glDepthFunc) X(glDepthMask)        \
  X(glDisable) X(glDrawArrays) X(glDrawArraysInstanced) X(glEnable) X(glEnableVertexAttribArray)     \
  X(glFinish) X(glFramebufferRenderbuffer) X(glGenBuffers) X(glGenFramebuffers)                      \
  X(glGenRenderbuffers) X(glGenTextures) X(glGenVertexArrays) X(glGetError) X(glGetFloatv) X(glGetIntegerv)         \
  X(glGetProgramInfoLog) X(glGetProgramiv) X(glGetShaderInfoLog) X(glGetShaderiv) X(glGetString)     \
  X(glGetUniformLocation) X(glLinkProgram) X(glPixelStorei) X(glReadBuffer) X(glReadPixels)         \
  X(glRenderbufferStorage) X(glShaderSource) X(glTexImage2D) X(glTexParameteri) X(glUniform1f)       \
  X(glUniform1i) X(glUniform2f) X(glUniform3f) X(glUniform4f) X(glUniformMatrix4fv) X(glUseProgram)  \
  X(glVertexAttribDivisor) X(glVertexAttribPointer) X(glViewport)

#define VIBROBED_GL_DECLARE(name) \
  using vibrobed_##name##_t = decltype(&::name); \
  extern vibrobed_##name##_t vibrobed_##name;
VIBROBED_GL_FUNCTIONS(VIBROBED_GL_DECLARE)
#undef VIBROBED_GL_DECLARE

#define glActiveTexture vibrobed_glActiveTexture
#define glAttachShader vibrobed_glAttachShader
#define glBindBuffer vibrobed_glBindBuffer
#define glBindFramebuffer vibrobed_glBindFramebuffer
#define glBindRenderbuffer vibrobed_glBindRenderbuffer
#define glBindTexture vibrobed_glBindTexture
#define glBindVertexArray vibrobed_glBindVertexArray
#define glBlendFunc vibrobed_glBlendFunc
#define glBufferData vibrobed_glBufferData
#define glCheckFramebufferStatus vibrobed_glCheckFramebufferStatus
#define glClear vibrobed_glClear
#define glClearColor vibrobed_glClearColor
#define glCompileShader vibrobed_glCompileShader
#define glCreateProgram vibrobed_glCreateProgram
#define glCreateShader vibrobed_glCreateShader
#define glDeleteBuffers vibrobed_glDeleteBuffers
#define glDeleteFramebuffers vibrobed_glDeleteFramebuffers
#define glDeleteProgram vibrobed_glDeleteProgram
#define glDeleteRenderbuffers vibrobed_glDeleteRenderbuffers
#define glDeleteShader vibrobed_glDeleteShader
#define glDeleteTextures vibrobed_glDeleteTextures
#define glDeleteVertexArrays vibrobed_glDeleteVertexArrays
#define glDepthFunc vibrobed_glDepthFunc
#define glDepthMask vibrobed_glDepthMask
#define glDisable vibrobed_glDisable
#define glDrawArrays vibrobed_glDrawArrays
#define glDrawArraysInstanced vibrobed_glDrawArraysInstanced
#define glEnable vibrobed_glEnable
#define glEnableVertexAttribArray vibrobed_glEnableVertexAttribArray
#define glFinish vibrobed_glFinish
#define glFramebufferRenderbuffer vibrobed_glFramebufferRenderbuffer
#define glGenBuffers vibrobed_glGenBuffers
#define glGenFramebuffers vibrobed_glGenFramebuffers
#define glGenRenderbuffers vibrobed_glGenRenderbuffers
#define glGenTextures vibrobed_glGenTextures
#define glGenVertexArrays vibrobed_glGenVertexArrays
#define glGetError vibrobed_glGetError
#define glGetFloatv vibrobed_glGetFloatv
#define glGetIntegerv vibrobed_glGetIntegerv
#define glGetProgramInfoLog vibrobed_glGetProgramInfoLog
#define glGetProgramiv vibrobed_glGetProgramiv
#define glGetShaderInfoLog vibrobed_glGetShaderInfoLog
#define glGetShaderiv vibrobed_glGetShaderiv
#define glGetString vibrobed_glGetString
#define glGetUniformLocation vibrobed_glGetUniformLocation
#define glLinkProgram vibrobed_glLinkProgram
#define glPixelStorei vibrobed_glPixelStorei
#define glReadBuffer vibrobed_glReadBuffer
#define glReadPixels vibrobed_glReadPixels
#define glRenderbufferStorage vibrobed_glRenderbufferStorage
#define glShaderSource vibrobed_glShaderSource
#define glTexImage2D vibrobed_glTexImage2D
#define glTexParameteri vibrobed_glTexParameteri
#define glUniform1f vibrobed_glUniform1f
#define glUniform1i vibrobed_glUniform1i
#define glUniform2f vibrobed_glUniform2f
#define glUniform3f vibrobed_glUniform3f
#define glUniform4f vibrobed_glUniform4f
#define glUniformMatrix4fv vibrobed_glUniformMatrix4fv
#define glUseProgram vibrobed_glUseProgram
#define glVertexAttribDivisor vibrobed_glVertexAttribDivisor
#define glVertexAttribPointer vibrobed_glVertexAttribPointer
#define glViewport vibrobed_glViewport

namespace vibrobed::render {

using GlProc = void (*)();
using GlProcLoader = GlProc (*)(const char* name);

// Fills the function pointers from the context that is current; call after every context
// switch between OSMesa and GLFW. Returns the name of the first missing function, or "".
const char* loadGl(GlProcLoader loader);

}  // namespace vibrobed::render
