#include "apps/editor/ui_font.h"

#include <array>
#include <system_error>

#include <backends/imgui_impl_opengl3.h>

#include "geometry/utf8_decode.h"

namespace arapedit::editor {
namespace {

// Latin-1 (ImGui's default), combining diacritics (a decomposed é), and the Greek letters,
// modifier letters, punctuation, arrows and maths signs the UI's text uses ("factorizing
// 2,767,426 vertices…", "→", "≈", "λ‖TᵀT − I‖²"). Static storage: the atlas reads the ranges
// when it builds, after AddFont returns.
constexpr ImWchar kBaseRanges[] = {0x0020, 0x00FF, 0x0100, 0x017F, 0x0300, 0x036F, 0x0370, 0x03FF, 0x1D2C, 0x1D6A,
                                   0x2000, 0x206F, 0x2190, 0x21FF, 0x2200, 0x22FF, 0};

constexpr std::array<const char*, 4> kFallbackFonts = {
    "/usr/share/fonts/truetype/wqy/wqy-microhei.ttc",
    "/usr/share/fonts/truetype/droid/DroidSansFallbackFull.ttf",
    "/usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc",
    "/usr/share/fonts/truetype/wqy/wqy-zenhei.ttc",
};

std::optional<std::filesystem::path> installed(const char* path) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return std::filesystem::path(path);
  return std::nullopt;
}

}  // namespace

UiFont::UiFont(float pixel_size) : pixel_size_(pixel_size) {
  base_ = installed("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");
  for (const char* path : kFallbackFonts)
    if ((fallback_ = installed(path))) break;
  build_atlas();
}

void UiFont::note_text(std::string_view utf8) {
  if (!fallback_) return;
  const ImFont* font = ImGui::GetIO().Fonts->Fonts.empty() ? nullptr : ImGui::GetIO().Fonts->Fonts[0];
  if (font == nullptr) return;
  for (std::size_t i = 0; i < utf8.size();) {
    const char32_t c = next_code_point(utf8, i);
    if (c < 0x100 || c > 0xFFFF) continue;  // Latin-1 is in the base font; ImWchar is 16 bits (malformed: too)
    const auto w = static_cast<ImWchar>(c);
    if (font->FindGlyphNoFallback(w) == nullptr && !merged_.contains(w)) wanted_.insert(w);
  }
}

bool UiFont::rebuild_if_needed() {
  if (wanted_.empty()) return false;
  merged_.insert(wanted_.begin(), wanted_.end());
  wanted_.clear();
  build_atlas();
  ImGui_ImplOpenGL3_DestroyFontsTexture();
  ImGui_ImplOpenGL3_CreateFontsTexture();
  return true;
}

void UiFont::build_atlas() {
  ImFontAtlas& atlas = *ImGui::GetIO().Fonts;
  atlas.Clear();
  if (base_) {
    atlas.AddFontFromFileTTF(base_->c_str(), pixel_size_, nullptr, kBaseRanges);
  } else {
    ImFontConfig config;
    config.SizePixels = pixel_size_;
    atlas.AddFontDefault(&config);
  }
  if (fallback_ && !merged_.empty()) {
    ImFontGlyphRangesBuilder builder;
    for (const ImWchar c : merged_) builder.AddChar(c);
    fallback_ranges_.clear();
    builder.BuildRanges(&fallback_ranges_);
    ImFontConfig merge;
    merge.MergeMode = true;  // into the base font: one font, drawn glyph by glyph from either
    atlas.AddFontFromFileTTF(fallback_->c_str(), pixel_size_, &merge, fallback_ranges_.Data);
  }
  atlas.Build();
}

}  // namespace arapedit::editor
