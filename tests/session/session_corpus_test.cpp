// Issue 9's session corpus: every file in tests/data/sessions/MANIFEST.txt either loads (with
// the listed warning) or is refused with the listed message. None may crash or hang.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/errors.h"
#include "session/dmat_import.h"
#include "session/sel_def_import.h"
#include "session/session.h"
#include "session_test_helpers.h"
#include "test_support.h"

using namespace arapedit;

namespace {

struct CorpusEntry {
  std::string file, kind, expect;
};

std::vector<CorpusEntry> read_manifest() {
  std::ifstream in(test::test_data("sessions/MANIFEST.txt"));
  std::vector<CorpusEntry> entries;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    CorpusEntry e;
    std::getline(fields, e.file, '\t');
    std::getline(fields, e.kind, '\t');
    std::getline(fields, e.expect);
    entries.push_back(e);
  }
  return entries;
}

}  // namespace

TEST_CASE("session corpus: every hostile file is refused by message, every valid one loads") {
  const std::vector<CorpusEntry> entries = read_manifest();
  REQUIRE(entries.size() >= 90);
  int refused = 0, loaded = 0;
  for (const CorpusEntry& e : entries) {
    CAPTURE(e.file);
    const auto path = test::test_data("sessions/" + e.file);
    REQUIRE(std::filesystem::exists(path));
    std::vector<std::string> warnings;
    if (e.kind == "error") {
      std::string message;
      try {
        load_session(path, &warnings);
        FAIL_CHECK("loaded, but should have been refused with: " << e.expect);
      } catch (const InvalidInputError& ex) {
        message = ex.what();
      } catch (const IOError& ex) {
        message = ex.what();
      }
      CAPTURE(message);
      CHECK(message.find(e.expect) != std::string::npos);
      // Every message starts with the file it is about.
      CHECK(message.rfind(path.string(), 0) == 0);
      ++refused;
    } else {
      REQUIRE(e.kind == "ok");
      Session s;
      CHECK_NOTHROW(s = load_session(path, &warnings));
      if (e.expect != "-") {
        bool found = false;
        for (const auto& w : warnings) found = found || w.find(e.expect) != std::string::npos;
        CAPTURE(warnings.size());
        CHECK_MESSAGE(found, "expected a warning containing: " << e.expect);
      }
      ++loaded;
    }
  }
  MESSAGE(refused << " corpus files refused, " << loaded << " loaded");
}

TEST_CASE("session corpus: the valid file's fingerprint matches tetra.off and it opens with its mesh") {
  const LoadedSession s = open_session_with_mesh(test::test_data("sessions/valid.json"));
  CHECK(s.mesh.num_vertices() == 4);
  CHECK(s.session.groups.size() == 2);
  const Constraints c = session_constraints(s.session, s.mesh.V);
  REQUIRE(c.indices == std::vector<int>{0, 1, 3});
  CHECK(c.targets.row(2) == Eigen::RowVector3d(0.0, 0.0, 1.5));
}

TEST_CASE("session corpus: truncating the valid file at every byte never crashes") {
  std::ifstream in(test::test_data("sessions/valid.json"), std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(text.size() > 500);
  int refused = 0;
  for (std::size_t n = 0; n < text.size(); ++n) {
    try {
      parse_session(std::string_view(text).substr(0, n), "cut.json", test::test_data("sessions"));
    } catch (const InvalidInputError&) {
      ++refused;
    }
  }
  // Every cut is refused except the one that drops only the final newline.
  CHECK(refused == static_cast<int>(text.size()) - 1);
}

TEST_CASE("session corpus: corrupting any byte of the valid file gives a clean error or a valid session") {
  std::ifstream in(test::test_data("sessions/valid.json"), std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const char replacements[] = {'"', '0', '9', '-', '.', 'e', '[', '}', ',', ':', 'x', '\0', '\xff', ' '};
  int refused = 0, loaded = 0, other = 0;
  std::string first_other;
  for (std::size_t i = 0; i < text.size(); ++i) {
    for (char r : replacements) {
      if (text[i] == r) continue;
      std::string corrupt = text;
      corrupt[i] = r;
      try {
        const Session s = parse_session(corrupt, "corrupt.json", test::test_data("sessions"));
        validate_session(s);  // whatever loads must be a valid session
        ++loaded;
      } catch (const InvalidInputError&) {
        ++refused;
      } catch (const std::exception& e) {
        if (other++ == 0) first_other = std::to_string(i) + ": " + e.what();
      }
    }
  }
  CAPTURE(first_other);
  CHECK(other == 0);  // nothing but InvalidInputError escapes
  CHECK(refused > loaded);
  MESSAGE(refused << " corruptions refused, " << loaded << " still valid sessions");
}

namespace {

// The outcome of a parse as text: the value, or the error's message (the kind first).
template <class Parse>
std::string outcome(Parse&& parse) {
  try {
    return "ok " + parse();
  } catch (const InvalidInputError& e) {
    return std::string("InvalidInputError ") + e.what();
  } catch (const std::exception& e) {
    return std::string("other ") + e.what();
  }
}

}  // namespace

TEST_CASE("importers: parse_sel / parse_def / parse_dmat (the fuzzers' entry points) agree with the file readers") {
  const auto dir = test::scratch_dir("importer_buffers");
  const std::vector<std::string> sels = {"0\n1\n2\n2\n", "0 1 # c\n2\r\n2", "0 1 2", "0 1 2 2 1", "0 3 2 2", ""};
  const std::vector<std::string> defs = {"1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0",
                                         "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 7", "1 0 nan 0\n", "# only\n"};
  const std::vector<std::string> dmats = {"1 4\n-1\n0\n1\n1\n", "4 1\n0 0 1 1\n", "1 4\n0 1\n", "2 x\n",
                                          std::string("0 0\n1 1\n\0\0\0\0\0\0\xf0\x3f", 16), "1 1\ninf\n"};
  int n = 0, errors = 0;
  for (const std::string& text : sels) {
    const auto path = dir / ("case" + std::to_string(n++) + ".sel");
    test::write_bytes(path, text);
    const auto join = [](const std::vector<int>& v) {
      std::string out;
      for (int x : v) out += std::to_string(x);
      return out;
    };
    const std::string from_file = outcome([&] { return join(read_sel_file(path, 4)); });
    CAPTURE(from_file);
    CHECK(outcome([&] { return join(parse_sel(text, path.string(), 4)); }) == from_file);
    errors += from_file.rfind("InvalidInputError", 0) == 0;
  }
  for (const std::string& text : defs) {
    const auto path = dir / ("case" + std::to_string(n++) + ".def");
    test::write_bytes(path, text);
    const auto show = [](const Eigen::Matrix4d& m) {
      std::ostringstream out;
      out << m;
      return out.str();
    };
    const std::string from_file = outcome([&] { return show(read_def_file(path)); });
    CAPTURE(from_file);
    CHECK(outcome([&] { return show(parse_def(text, path.string())); }) == from_file);
    errors += from_file.rfind("InvalidInputError", 0) == 0;
  }
  for (const std::string& text : dmats) {
    const auto path = dir / ("case" + std::to_string(n++) + ".dmat");
    test::write_bytes(path, text);
    const auto show = [](const DmatMatrix& m) {
      std::string out = std::to_string(m.rows) + "x" + std::to_string(m.cols);
      for (double v : m.values) {
        out += ' ';  // not `" " + to_string(v)`: GCC 12 warns falsely (-Wrestrict) on that form
        out += std::to_string(v);
      }
      return out;
    };
    const std::string from_file = outcome([&] { return show(read_dmat_file(path)); });
    CAPTURE(from_file);
    CHECK(outcome([&] { return show(parse_dmat(text, path.string())); }) == from_file);
    errors += from_file.rfind("InvalidInputError", 0) == 0;
  }
  CHECK(errors == 11);  // the lists above hold 2 valid .sel, 1 valid .def and 3 valid .dmat
}
