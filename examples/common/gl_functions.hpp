#pragma once
// The GL functions the examples call, loaded through whatever loader its context gives
// (glfwGetProcAddress, or gridshadow's offscreen context): the application's own table, which
// gridshadow never touches (it keeps its own, private one).

#include <GL/glcorearb.h>

#include <gridshadow/gpu_grid.hpp>

#define EMBED_GL_FUNCTIONS(X)                                                                      \
    X(PFNGLACTIVETEXTUREPROC, glActiveTexture) X(PFNGLATTACHSHADERPROC, glAttachShader)            \
    X(PFNGLBINDBUFFERPROC, glBindBuffer) X(PFNGLDRAWARRAYSPROC, glDrawArrays)                      \
    X(PFNGLUNIFORM2FVPROC, glUniform2fv) X(PFNGLCLEARBUFFERIVPROC, glClearBufferiv)                  \
    X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer) X(PFNGLBINDTEXTUREPROC, glBindTexture)          \
    X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray) X(PFNGLBUFFERDATAPROC, glBufferData)            \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus) X(PFNGLCLEARPROC, glClear)        \
    X(PFNGLCLEARBUFFERFVPROC, glClearBufferfv) X(PFNGLCOMPILESHADERPROC, glCompileShader)          \
    X(PFNGLCREATEPROGRAMPROC, glCreateProgram) X(PFNGLCREATESHADERPROC, glCreateShader)            \
    X(PFNGLDELETESHADERPROC, glDeleteShader) X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)                \
    X(PFNGLDISABLEPROC, glDisable)                                                                 \
    X(PFNGLDRAWELEMENTSPROC, glDrawElements) X(PFNGLENABLEPROC, glEnable)                          \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray) X(PFNGLFINISHPROC, glFinish)    \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D) X(PFNGLGENBUFFERSPROC, glGenBuffers)  \
    X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers) X(PFNGLGENTEXTURESPROC, glGenTextures)          \
    X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays) X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog) \
    X(PFNGLGETPROGRAMIVPROC, glGetProgramiv) X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)      \
    X(PFNGLGETSHADERIVPROC, glGetShaderiv) X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)    \
    X(PFNGLLINKPROGRAMPROC, glLinkProgram) X(PFNGLPIXELSTOREIPROC, glPixelStorei)                  \
    X(PFNGLREADBUFFERPROC, glReadBuffer) X(PFNGLREADPIXELSPROC, glReadPixels)                      \
    X(PFNGLSHADERSOURCEPROC, glShaderSource) X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                  \
    X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                                                     \
    X(PFNGLUNIFORM1IPROC, glUniform1i) X(PFNGLUNIFORM3FVPROC, glUniform3fv)                        \
    X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv) X(PFNGLUSEPROGRAMPROC, glUseProgram)          \
    X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer) X(PFNGLVIEWPORTPROC, glViewport)

struct Gl {
#define EMBED_GL_MEMBER(type, name) type name = nullptr;
    EMBED_GL_FUNCTIONS(EMBED_GL_MEMBER)
#undef EMBED_GL_MEMBER
    /// Loads every function; throws std::runtime_error naming the first one missing.
    explicit Gl(const gridshadow::GetProcAddress& get);
};
