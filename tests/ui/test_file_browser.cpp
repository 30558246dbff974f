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

// Sets $HOME (unsets it for nothing) for one test and puts the old value back.
class HomeFolder {
 public:
  explicit HomeFolder(const std::optional<std::filesystem::path>& home) {
    if (const char* old = std::getenv("HOME")) old_ = old;
    if (home) {
      ::setenv("HOME", home->c_str(), 1);
    } else {
      ::unsetenv("HOME");
    }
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
  browser.file_name = "~//meshes/bunny.obj";  // a doubled slash still means inside the home folder
  CHECK(browser.chosen_path() == home / "meshes" / "bunny.obj");
  browser.file_name = "~other/bunny.obj";  // another user's home is not guessed: a plain name
  CHECK(browser.chosen_path() == browser.directory() / "~other/bunny.obj");
}

TEST_CASE("with HOME unset a name starting with ~ names no file and says why") {
  const auto dir = test::scratch_dir("file_browser_no_home");
  const HomeFolder no_home(std::nullopt);
  CHECK_FALSE(ui::FileBrowser::home_folder());
  ui::FileBrowser browser(dir);
  browser.file_name = "~/meshes/bunny.obj";
  CHECK(browser.chosen_path().empty());  // not a folder named "~" inside the dialog's
  CHECK(browser.name_refusal().find("HOME is not set") != std::string::npos);
  browser.file_name = "bunny.obj";
  CHECK(browser.name_refusal().empty());
  CHECK(browser.chosen_path() == browser.directory() / "bunny.obj");
  const HomeFolder empty_home(std::filesystem::path{});
  CHECK_FALSE(ui::FileBrowser::home_folder());
}
