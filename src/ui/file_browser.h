#pragma once
// FileBrowser: the model behind the editor's simple file dialog — a current folder, its
// entries (folders first, then files matching the extension filter, each sorted by name), the
// file name being typed, and navigation. No ImGui here: the app draws it.
// Errors (unreadable folder) are reported in error(), never thrown, so the dialog stays usable.
// Thread-safety: a plain value, used by one thread.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace arapedit::ui {

struct DirectoryEntry {
  std::string name;
  bool is_directory = false;
  std::uintmax_t size = 0;  ///< bytes, files only
};

class FileBrowser {
 public:
  /// `extensions` lower-case with the dot (".obj"); empty shows every file.
  explicit FileBrowser(std::filesystem::path directory = std::filesystem::current_path(),
                       std::vector<std::string> extensions = {});

  /// Opens `directory` (made absolute); on failure keeps the old one and sets error().
  bool navigate(const std::filesystem::path& directory);
  bool go_up() { return navigate(directory_.parent_path()); }
  void refresh();
  void set_extensions(std::vector<std::string> extensions);

  [[nodiscard]] const std::filesystem::path& directory() const { return directory_; }
  [[nodiscard]] const std::vector<DirectoryEntry>& entries() const { return entries_; }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] const std::vector<std::string>& extensions() const { return extensions_; }

  /// The file name field: a plain name resolves inside directory(), an absolute path as is,
  /// "~" or "~/name" inside $HOME.
  std::string file_name;
  /// The path file_name names; empty when it names none (nothing typed, or name_refusal()).
  [[nodiscard]] std::filesystem::path chosen_path() const;
  /// Why file_name names no path although typed ("~" with HOME unset), for the dialog to say;
  /// empty otherwise.
  [[nodiscard]] std::string name_refusal() const;
  /// $HOME; nothing when it is unset or empty.
  [[nodiscard]] static std::optional<std::filesystem::path> home_folder();
  /// True if `name` has one of the filter's extensions (case-insensitive), or no filter is set.
  [[nodiscard]] bool matches(const std::string& name) const;

 private:
  std::filesystem::path directory_;
  std::vector<std::string> extensions_;
  std::vector<DirectoryEntry> entries_;
  std::string error_;
};

}  // namespace arapedit::ui
