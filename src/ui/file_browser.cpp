#include "ui/file_browser.h"

#include <algorithm>
#include <cstdlib>
#include <system_error>

#include "geometry/file_names.h"

namespace arapedit::ui {

FileBrowser::FileBrowser(std::filesystem::path directory, std::vector<std::string> extensions)
    : extensions_(std::move(extensions)) {
  std::error_code ec;
  directory_ = std::filesystem::absolute(directory, ec).lexically_normal();
  refresh();
}

bool FileBrowser::matches(const std::string& name) const {
  if (extensions_.empty()) return true;
  const std::string n = ascii_lower(name);
  return std::any_of(extensions_.begin(), extensions_.end(), [&](const std::string& ext) {
    return n.size() >= ext.size() && n.compare(n.size() - ext.size(), ext.size(), ext) == 0;
  });
}

void FileBrowser::set_extensions(std::vector<std::string> extensions) {
  extensions_ = std::move(extensions);
  refresh();
}

bool FileBrowser::navigate(const std::filesystem::path& directory) {
  std::error_code ec;
  const auto target = std::filesystem::absolute(directory, ec).lexically_normal();
  if (ec || !std::filesystem::is_directory(target, ec)) {
    error_ = "not a folder: " + directory.string();
    return false;
  }
  const auto previous = directory_;
  directory_ = target;
  refresh();
  if (!error_.empty()) {
    directory_ = previous;
    const std::string message = error_;
    refresh();
    error_ = message;
    return false;
  }
  return true;
}

void FileBrowser::refresh() {
  entries_.clear();
  error_.clear();
  std::error_code ec;
  std::filesystem::directory_iterator it(directory_, std::filesystem::directory_options::skip_permission_denied, ec);
  if (ec) {
    error_ = "cannot list " + directory_.string() + ": " + ec.message();
    return;
  }
  for (; it != std::filesystem::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const auto& entry = *it;
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // hidden files stay hidden
    std::error_code e2;
    const bool is_dir = entry.is_directory(e2);
    if (!is_dir && !matches(name)) continue;
    DirectoryEntry d;
    d.name = name;
    d.is_directory = is_dir;
    if (!is_dir) d.size = entry.file_size(e2);
    entries_.push_back(std::move(d));
  }
  std::sort(entries_.begin(), entries_.end(), [](const DirectoryEntry& a, const DirectoryEntry& b) {
    if (a.is_directory != b.is_directory) return a.is_directory;
    return ascii_lower(a.name) < ascii_lower(b.name);
  });
}

namespace {

// "~" and "~/..." are the home folder, as in a shell (and Blender's and GTK's dialogs); "~user"
// is not guessed.
bool names_home(const std::string& name) { return name == "~" || name.starts_with("~/"); }

}  // namespace

std::optional<std::filesystem::path> FileBrowser::home_folder() {
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0') return std::nullopt;
  return std::filesystem::path(home);
}

std::string FileBrowser::name_refusal() const {
  if (names_home(file_name) && !home_folder()) return "~ is the home folder, but HOME is not set: type the whole path";
  return {};
}

std::filesystem::path FileBrowser::chosen_path() const {
  if (file_name.empty()) return {};
  if (names_home(file_name)) {
    const std::optional<std::filesystem::path> home = home_folder();
    if (!home) return {};
    // "~//x" is x in the home folder too (an absolute right side would replace the home).
    const std::size_t inside_from = std::min(file_name.find_first_not_of('/', 1), file_name.size());
    const std::string inside = file_name.substr(inside_from);
    return (inside.empty() ? *home : *home / inside).lexically_normal();
  }
  const std::filesystem::path p(file_name);
  return p.is_absolute() ? p : directory_ / p;
}

}  // namespace arapedit::ui
