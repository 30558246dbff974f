#pragma once
// GlFunctions: the table of OpenGL 3.3 core entry points the renderer uses, loaded through the
// current context's get-proc-address callback (glfwGetProcAddress or OSMesaGetProcAddress).
//
// Why a table and not direct gl* calls: libOSMesa and glvnd's libGL both export gl* symbols,
// so a direct call would bind to whichever library the linker saw first, not to the context we
// created. Every GL call in src/render goes through an instance of this table instead.
//
// The list below is exactly what src/render calls; add an entry when a new function is needed.
// KHR_debug's two functions are optional (null when the context lacks them).
//
// Errors: the constructor throws GLError naming every missing function. check() throws
// GLError for a pending glGetError code or a KHR_debug error message, naming the call site.
// Thread-safety: use only on the thread where its context is current.
#include <string>
#include <vector>

// Types, enums and PFN typedefs only: without GL_GLEXT_PROTOTYPES no gl* symbol is declared,
// so nothing can accidentally link against libGL or libOSMesa's exports.
#include <GL/glcorearb.h>

namespace arapedit {

using GlProc = void (*)();
/// glfwGetProcAddress and OSMesaGetProcAddress both have this signature.
using GlProcLoader = GlProc (*)(const char* name);

// X(return type, name without the "gl" prefix, (parameters)). Signatures are spelled out
// rather than taken from PFNGL...PROC typedefs: those for GL 1.0/1.1 are missing when
// another header included <GL/gl.h> first.
#define ARAPEDIT_GL_FUNCTIONS(X) \
  X(GLenum, GetError, (void)) \
  X(void, GetIntegerv, (GLenum pname, GLint *data)) \
  X(const GLubyte *, GetString, (GLenum name)) \
  X(const GLubyte *, GetStringi, (GLenum name, GLuint index)) \
  X(void, Enable, (GLenum cap)) \
  X(void, Disable, (GLenum cap)) \
  X(void, Viewport, (GLint x, GLint y, GLsizei width, GLsizei height)) \
  X(void, Scissor, (GLint x, GLint y, GLsizei width, GLsizei height)) \
  X(void, Clear, (GLbitfield mask)) \
  X(void, ClearColor, (GLfloat red, GLfloat green, GLfloat blue, GLfloat alpha)) \
  X(void, ClearDepth, (GLdouble depth)) \
  X(void, DepthFunc, (GLenum func)) \
  X(void, DepthMask, (GLboolean flag)) \
  X(void, PolygonOffset, (GLfloat factor, GLfloat units)) \
  X(void, BlendFuncSeparate, (GLenum sfactorRGB, GLenum dfactorRGB, GLenum sfactorAlpha, GLenum dfactorAlpha)) \
  X(void, PixelStorei, (GLenum pname, GLint param)) \
  X(void, ReadPixels, (GLint x, GLint y, GLsizei width, GLsizei height, GLenum format, GLenum type, void *pixels)) \
  X(void, GenVertexArrays, (GLsizei n, GLuint *arrays)) \
  X(void, DeleteVertexArrays, (GLsizei n, const GLuint *arrays)) \
  X(void, BindVertexArray, (GLuint array)) \
  X(void, GenBuffers, (GLsizei n, GLuint *buffers)) \
  X(void, DeleteBuffers, (GLsizei n, const GLuint *buffers)) \
  X(void, BindBuffer, (GLenum target, GLuint buffer)) \
  X(void, BufferData, (GLenum target, GLsizeiptr size, const void *data, GLenum usage)) \
  X(void, BufferSubData, (GLenum target, GLintptr offset, GLsizeiptr size, const void *data)) \
  X(void, VertexAttribPointer, (GLuint index, GLint size, GLenum type, GLboolean normalized, GLsizei stride, const void *pointer)) \
  X(void, EnableVertexAttribArray, (GLuint index)) \
  X(void, DisableVertexAttribArray, (GLuint index)) \
  X(void, DrawArrays, (GLenum mode, GLint first, GLsizei count)) \
  X(void, DrawElements, (GLenum mode, GLsizei count, GLenum type, const void *indices)) \
  X(GLuint, CreateShader, (GLenum type)) \
  X(void, ShaderSource, (GLuint shader, GLsizei count, const GLchar *const*string, const GLint *length)) \
  X(void, CompileShader, (GLuint shader)) \
  X(void, GetShaderiv, (GLuint shader, GLenum pname, GLint *params)) \
  X(void, GetShaderInfoLog, (GLuint shader, GLsizei bufSize, GLsizei *length, GLchar *infoLog)) \
  X(void, DeleteShader, (GLuint shader)) \
  X(GLuint, CreateProgram, (void)) \
  X(void, AttachShader, (GLuint program, GLuint shader)) \
  X(void, DetachShader, (GLuint program, GLuint shader)) \
  X(void, LinkProgram, (GLuint program)) \
  X(void, GetProgramiv, (GLuint program, GLenum pname, GLint *params)) \
  X(void, GetProgramInfoLog, (GLuint program, GLsizei bufSize, GLsizei *length, GLchar *infoLog)) \
  X(void, DeleteProgram, (GLuint program)) \
  X(void, UseProgram, (GLuint program)) \
  X(GLint, GetUniformLocation, (GLuint program, const GLchar *name)) \
  X(void, Uniform1i, (GLint location, GLint v0)) \
  X(void, Uniform1f, (GLint location, GLfloat v0)) \
  X(void, Uniform2f, (GLint location, GLfloat v0, GLfloat v1)) \
  X(void, Uniform3f, (GLint location, GLfloat v0, GLfloat v1, GLfloat v2)) \
  X(void, Uniform3fv, (GLint location, GLsizei count, const GLfloat *value)) \
  X(void, Uniform4f, (GLint location, GLfloat v0, GLfloat v1, GLfloat v2, GLfloat v3)) \
  X(void, UniformMatrix3fv, (GLint location, GLsizei count, GLboolean transpose, const GLfloat *value)) \
  X(void, UniformMatrix4fv, (GLint location, GLsizei count, GLboolean transpose, const GLfloat *value)) \
  X(void, GenFramebuffers, (GLsizei n, GLuint *framebuffers)) \
  X(void, DeleteFramebuffers, (GLsizei n, const GLuint *framebuffers)) \
  X(void, BindFramebuffer, (GLenum target, GLuint framebuffer)) \
  X(void, FramebufferRenderbuffer, (GLenum target, GLenum attachment, GLenum renderbuffertarget, GLuint renderbuffer)) \
  X(GLenum, CheckFramebufferStatus, (GLenum target)) \
  X(void, BlitFramebuffer, (GLint srcX0, GLint srcY0, GLint srcX1, GLint srcY1, GLint dstX0, GLint dstY0, GLint dstX1, GLint dstY1, GLbitfield mask, GLenum filter)) \
  X(void, GenRenderbuffers, (GLsizei n, GLuint *renderbuffers)) \
  X(void, DeleteRenderbuffers, (GLsizei n, const GLuint *renderbuffers)) \
  X(void, BindRenderbuffer, (GLenum target, GLuint renderbuffer)) \
  X(void, RenderbufferStorage, (GLenum target, GLenum internalformat, GLsizei width, GLsizei height)) \
  X(void, RenderbufferStorageMultisample, (GLenum target, GLsizei samples, GLenum internalformat, GLsizei width, GLsizei height)) \
  X(void, GenTextures, (GLsizei n, GLuint *textures)) \
  X(void, DeleteTextures, (GLsizei n, const GLuint *textures)) \
  X(void, BindTexture, (GLenum target, GLuint texture)) \
  X(void, ActiveTexture, (GLenum texture)) \
  X(void, TexImage2D, (GLenum target, GLint level, GLint internalformat, GLsizei width, GLsizei height, GLint border, GLenum format, GLenum type, const void *pixels)) \
  X(void, TexParameteri, (GLenum target, GLenum pname, GLint param)) \
  X(void, FramebufferTexture2D, (GLenum target, GLenum attachment, GLenum textarget, GLuint texture, GLint level))

class GlFunctions {
 public:
  /// Loads every entry of ARAPEDIT_GL_FUNCTIONS with `loader`. A context must be current.
  /// `debug`: install a KHR_debug callback (when available) so check() also reports what
  /// the driver said. \throw GLError listing the functions the loader could not find, or when
  /// the context is older than OpenGL 3.3.
  explicit GlFunctions(GlProcLoader loader, bool debug = default_debug());
  ~GlFunctions();
  GlFunctions(const GlFunctions&) = delete;  // the debug callback holds `this`
  GlFunctions& operator=(const GlFunctions&) = delete;

#define ARAPEDIT_GL_DECLARE_MEMBER(ret, name, params) ret(APIENTRYP name) params = nullptr;
  ARAPEDIT_GL_FUNCTIONS(ARAPEDIT_GL_DECLARE_MEMBER)
#undef ARAPEDIT_GL_DECLARE_MEMBER

  // KHR_debug (GL 4.3 core or the extension); null when unavailable.
  PFNGLDEBUGMESSAGECALLBACKPROC DebugMessageCallback = nullptr;
  PFNGLDEBUGMESSAGECONTROLPROC DebugMessageControl = nullptr;

  /// Throws GLError("<what> (<file>:<line>): GL_INVALID_ENUM ...") when glGetError reports an
  /// error or the debug callback recorded an error message since the last check.
  void check(const char* what, const char* file, int line) const;

  /// True when check() also sees KHR_debug messages.
  [[nodiscard]] bool debug_output() const { return debug_output_; }
  /// "4.5 (Core Profile) Mesa 22.3.6" and "llvmpipe (LLVM 15.0.6, 256 bits)".
  [[nodiscard]] const std::string& version() const { return version_; }
  [[nodiscard]] const std::string& renderer() const { return renderer_; }
  [[nodiscard]] bool has_extension(const std::string& name) const;

  /// Debug builds (ARAPEDIT_GL_DEBUG) check after every group of calls and install KHR_debug.
  static bool default_debug();

  /// Called by the KHR_debug callback; not for general use.
  void record_debug_message(GLenum type, GLenum severity, const char* message) const;

 private:
  bool debug_output_ = false;
  std::string version_, renderer_;
  std::vector<std::string> extensions_;
  mutable std::vector<std::string> debug_errors_;
};

}  // namespace arapedit

// Checks GL errors after a group of calls in debug builds; compiles to nothing in release
// builds (glGetError can stall a real GPU's pipeline). Resource creation checks always.
#ifdef ARAPEDIT_GL_DEBUG
#define ARAPEDIT_GL_CHECK(gl, what) (gl).check((what), __FILE__, __LINE__)
#else
#define ARAPEDIT_GL_CHECK(gl, what) ((void)0)
#endif
#define ARAPEDIT_GL_CHECK_ALWAYS(gl, what) (gl).check((what), __FILE__, __LINE__)
