#pragma once
// ShaderProgram: one linked GLSL program (vertex, optional geometry, fragment stage) with a
// cache of uniform locations. Compiled once; the renderer never recompiles on data updates.
// \throw GLError naming the shader file and quoting the driver's log when a stage fails to
// compile or the program fails to link.
// Thread-safety: GL thread only.
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "render/gl_functions.h"

namespace arapedit {

class ShaderProgram {
 public:
  /// Builds from shader file names (resolved through shader_source); `geometry` may be empty.
  /// Each of `defines` (e.g. "DIRECT") becomes a `#define` line after every stage's #version
  /// line, so one file serves several specialised programs instead of near-copies.
  ShaderProgram(const GlFunctions& gl, const std::string& vertex, const std::string& geometry,
                const std::string& fragment, const std::vector<std::string>& defines = {});
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const;
  [[nodiscard]] GLuint id() const { return program_; }
  /// Location of a uniform, −1 when the linker removed it (setters then do nothing, as GL).
  [[nodiscard]] GLint location(const char* name) const;

  // Setters; the program must be in use.
  void set(const char* name, int value) const;
  void set(const char* name, float value) const;
  void set(const char* name, const Eigen::Vector2f& value) const;
  void set(const char* name, const Eigen::Vector3f& value) const;
  void set(const char* name, const Eigen::Vector4f& value) const;
  void set(const char* name, const Eigen::Matrix3f& value) const;
  void set(const char* name, const Eigen::Matrix4f& value) const;

 private:
  GLuint compile(GLenum stage, const std::string& file, const std::vector<std::string>& defines) const;

  const GlFunctions& gl_;
  GLuint program_ = 0;
  std::string label_;  // "mesh.vert.glsl + mesh.frag.glsl", for messages
  mutable std::unordered_map<std::string, GLint> locations_;
};

}  // namespace arapedit
