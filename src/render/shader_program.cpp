#include "render/shader_program.h"

#include <algorithm>
#include <vector>

#include "render/gl_error.h"
#include "render/shader_sources.h"

namespace arapedit {
namespace {

std::string info_log(const GlFunctions& gl, GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program)
    gl.GetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  else
    gl.GetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  if (length <= 1) return "(no log)";
  std::vector<char> log(static_cast<std::size_t>(length));
  if (is_program)
    gl.GetProgramInfoLog(object, length, nullptr, log.data());
  else
    gl.GetShaderInfoLog(object, length, nullptr, log.data());
  return std::string(log.data());
}

}  // namespace

ShaderProgram::ShaderProgram(const GlFunctions& gl, const std::string& vertex, const std::string& geometry,
                             const std::string& fragment, const std::vector<std::string>& defines)
    : gl_(gl) {
  label_ = vertex + (geometry.empty() ? "" : " + " + geometry) + " + " + fragment;
  for (const std::string& d : defines) label_ += " [" + d + "]";
  std::vector<GLuint> shaders;
  auto release = [&] {
    for (GLuint s : shaders) gl_.DeleteShader(s);
  };
  try {
    shaders.push_back(compile(GL_VERTEX_SHADER, vertex, defines));
    if (!geometry.empty()) shaders.push_back(compile(GL_GEOMETRY_SHADER, geometry, defines));
    shaders.push_back(compile(GL_FRAGMENT_SHADER, fragment, defines));
  } catch (...) {
    release();
    throw;
  }
  program_ = gl_.CreateProgram();
  for (GLuint s : shaders) gl_.AttachShader(program_, s);
  gl_.LinkProgram(program_);
  for (GLuint s : shaders) gl_.DetachShader(program_, s);
  release();
  GLint ok = GL_FALSE;
  gl_.GetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = info_log(gl_, program_, true);
    gl_.DeleteProgram(program_);
    throw GLError("linking " + label_ + " failed:\n" + log);
  }
  try {
    ARAPEDIT_GL_CHECK_ALWAYS(gl_, ("building shader program " + label_).c_str());
  } catch (...) {
    gl_.DeleteProgram(program_);  // the destructor does not run for a constructor that throws
    throw;
  }
}

ShaderProgram::~ShaderProgram() { gl_.DeleteProgram(program_); }

GLuint ShaderProgram::compile(GLenum stage, const std::string& file, const std::vector<std::string>& defines) const {
  std::string source = shader_source(file);
  if (!defines.empty()) {
    // After the #version line, which GLSL requires to come first.
    const std::size_t version = source.find("#version");
    const std::size_t line_end = version == std::string::npos ? std::string::npos : source.find('\n', version);
    if (line_end == std::string::npos) throw GLError("shaders/" + file + ": no #version line to put defines after");
    std::string lines;
    for (const std::string& d : defines) lines += "#define " + d + "\n";
    // Keep the driver's error line numbers those of the file.
    const auto next_line = std::count(source.begin(), source.begin() + static_cast<std::ptrdiff_t>(line_end), '\n') + 2;
    lines += "#line " + std::to_string(next_line) + "\n";
    source.insert(line_end + 1, lines);
  }
  const GLuint shader = gl_.CreateShader(stage);
  const char* text = source.c_str();
  const auto length = static_cast<GLint>(source.size());
  gl_.ShaderSource(shader, 1, &text, &length);
  gl_.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl_.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = info_log(gl_, shader, false);
    gl_.DeleteShader(shader);
    throw GLError("compiling shaders/" + file + " failed:\n" + log);
  }
  return shader;
}

void ShaderProgram::use() const { gl_.UseProgram(program_); }

GLint ShaderProgram::location(const char* name) const {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  const GLint loc = gl_.GetUniformLocation(program_, name);
  locations_.emplace(name, loc);
  return loc;
}

void ShaderProgram::set(const char* name, int value) const { gl_.Uniform1i(location(name), value); }
void ShaderProgram::set(const char* name, float value) const { gl_.Uniform1f(location(name), value); }
void ShaderProgram::set(const char* name, const Eigen::Vector2f& v) const {
  gl_.Uniform2f(location(name), v.x(), v.y());
}
void ShaderProgram::set(const char* name, const Eigen::Vector3f& v) const {
  gl_.Uniform3f(location(name), v.x(), v.y(), v.z());
}
void ShaderProgram::set(const char* name, const Eigen::Vector4f& v) const {
  gl_.Uniform4f(location(name), v.x(), v.y(), v.z(), v.w());
}
// Eigen is column-major, as GL expects: no transpose.
void ShaderProgram::set(const char* name, const Eigen::Matrix3f& m) const {
  gl_.UniformMatrix3fv(location(name), 1, GL_FALSE, m.data());
}
void ShaderProgram::set(const char* name, const Eigen::Matrix4f& m) const {
  gl_.UniformMatrix4fv(location(name), 1, GL_FALSE, m.data());
}

}  // namespace arapedit
