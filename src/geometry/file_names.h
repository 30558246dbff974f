#pragma once
// File names are matched the way users type them: ".OBJ" is an OBJ file, "Arm.Session.JSON" a
// session. ASCII only on purpose: std::tolower on a UTF-8 byte would depend on the C locale.
#include <filesystem>
#include <string>

namespace arapedit {

/// "Arm.OBJ" → "arm.obj". Bytes outside A–Z are kept as they are.
inline std::string ascii_lower(std::string text) {
  for (char& c : text)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return text;
}

/// "mesh.OBJ" → ".obj"; "" when the name has no extension.
inline std::string lower_case_extension(const std::filesystem::path& path) {
  return ascii_lower(path.extension().string());
}

}  // namespace arapedit
