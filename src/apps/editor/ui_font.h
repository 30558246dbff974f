#pragma once
// The editor's font atlas: DejaVu Sans for the UI's own text, plus the glyphs of other scripts
// (CJK, kana, Hangul, ...) that the text on screen uses — group names, file names, messages —
// merged in from a fallback font installed on the system (WenQuanYi Micro Hei, Droid Sans
// Fallback or Noto Sans CJK), so that a group named 右腕 does not show as "??". Only the glyphs
// in use: the whole CJK block would take a 4096² atlas and a second to build at start. The
// atlas is rebuilt between frames when a new one is needed, which is rare (a name typed or
// opened), and never again for a character the fallback lacks.
// Dear ImGui 1.86 keeps glyphs in 16 bits: characters past U+FFFF stay "?".
// Thread-safety: the UI thread only (it owns the ImGui context and the GL context).
#include <filesystem>
#include <optional>
#include <set>
#include <string_view>

#include <imgui.h>

namespace arapedit::editor {

class UiFont {
 public:
  /// Loads the base font (if installed) at `pixel_size` into the current ImGui context's atlas;
  /// the OpenGL backend creates the texture in its first frame.
  explicit UiFont(float pixel_size);

  /// Notes the characters of `utf8` that the atlas lacks; cheap for text it already covers.
  void note_text(std::string_view utf8);
  /// Between frames (outside NewFrame … Render): rebuilds the atlas and its GL texture when
  /// note_text found characters the fallback font can add. Returns true if it did.
  bool rebuild_if_needed();

  /// The fallback font in use, if one is installed.
  [[nodiscard]] const std::optional<std::filesystem::path>& fallback() const { return fallback_; }

 private:
  void build_atlas();

  float pixel_size_;
  std::optional<std::filesystem::path> base_, fallback_;
  std::set<ImWchar> merged_;     ///< asked for from the fallback (present or not)
  std::set<ImWchar> wanted_;     ///< noted since the last build, not yet asked for
  ImVector<ImWchar> fallback_ranges_;  ///< the atlas reads them when it builds
};

}  // namespace arapedit::editor
