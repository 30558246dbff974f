// The file dialog's model: how a typed name becomes a path.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "test_support.h"
#include "ui/file_browser.h"

using namespace arapedit;

namespace {

// Sets $HOME for one test and puts the old value back.
class HomeFolder {
 public:
  explicit HomeFolder(const std::filesystem::path& home) {
    if (const char* old = std::getenv("HOME")) old_ = old;
    ::setenv("HOME", home.c_str(), 1);
  }
  ~HomeFolder() {
    if (old_) {
      ::setenv("HOME", old_->c_str(), 1);
    } else {
      ::unsetenv("HOME");
    }
  }
  HomeFolder(const HomeFolder&) = delete;
  HomeFolder& operator=(const HomeFolder&) = delete;

 private:
  std::optional<std::string> old_;
};

}  // namespace

TEST_CASE("a typed name resolves in the dialog's folder, an absolute path as is, ~ in the home folder") {
  const auto dir = test::scratch_dir("file_browser");
  const auto home = dir / "home";
  std::filesystem::create_directories(home / "meshes");
  const HomeFolder set_home(home);
  ui::FileBrowser browser(dir);
  CHECK(browser.chosen_path().empty());
  browser.file_name = "bunny.obj";
  CHECK(browser.chosen_path() == browser.directory() / "bunny.obj");
  browser.file_name = "/elsewhere/bunny.obj";
  CHECK(browser.chosen_path() == "/elsewhere/bunny.obj");
  browser.file_name = "~/meshes/bunny.obj";
  CHECK(browser.chosen_path() == home / "meshes" / "bunny.obj");
  browser.file_name = std::string(1, '~');  // (a literal here trips GCC 12's false -Wrestrict)
  CHECK(browser.chosen_path() == home);
  browser.file_name = "~other/bunny.obj";  // another user's home is not guessed: a plain name
  CHECK(browser.chosen_path() == browser.directory() / "~other/bunny.obj");
}
