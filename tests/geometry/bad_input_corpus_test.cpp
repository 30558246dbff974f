// The bad-input corpus (tests/data/bad_input, listed in expected.txt): every file gives the
// expected error, by type and message, or a valid mesh with the expected counts; no reader
// allocates much more than the file's size on the way. Plus every-prefix truncation and
// deterministic byte-corruption sweeps over valid files of each format.
//
// This binary links allocation_counter.cpp, which replaces the global operator new, to measure
// the peak of live heap bytes during each read (Eigen allocates with malloc and is not counted,
// but it only ever allocates the final, actual-size mesh). Under sanitizers the bound is unchecked.
#include <doctest/doctest.h>

#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "geometry/mesh_validation.h"
#include "allocation_counter.h"
#include "test_support.h"

namespace {

struct Expectation {
  std::string kind;
  std::string detail;
};

std::map<std::string, Expectation> load_manifest() {
  std::ifstream in(arapedit::test::test_data("bad_input/expected.txt"));
  std::map<std::string, Expectation> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::size_t a = line.find('\t'), b = line.find('\t', a + 1);
    REQUIRE(a != std::string::npos);
    REQUIRE(b != std::string::npos);
    out[line.substr(0, a)] = {line.substr(a + 1, b - a - 1), line.substr(b + 1)};
  }
  return out;
}

struct Outcome {
  std::string kind;  // OK, InvalidInputError, IOError, or what else escaped
  std::string message;
  arapedit::Mesh mesh;
  std::size_t peak_bytes = 0;
};

Outcome read(const std::filesystem::path& p) {
  Outcome o;
  const arapedit::test::AllocationPeak peak;
  try {
    arapedit::MeshReadReport report;
    o.mesh = arapedit::read_mesh(p, &report);
    o.kind = "OK";
  } catch (const arapedit::InvalidInputError& e) {
    o.kind = "InvalidInputError";
    o.message = e.what();
  } catch (const arapedit::IOError& e) {
    o.kind = "IOError";
    o.message = e.what();
  } catch (const std::exception& e) {
    o.kind = std::string("unexpected std::exception");
    o.message = e.what();
  }
  o.peak_bytes = peak.bytes();
  return o;
}

/// A read either fails with InvalidInputError or yields a structurally valid mesh.
void check_safe(const Outcome& o) {
  CAPTURE(o.message);
  if (o.kind == "OK") {
    CHECK_NOTHROW(arapedit::validate_mesh(o.mesh));
  } else {
    CHECK(o.kind == "InvalidInputError");
  }
}

}  // namespace

TEST_CASE("bad-input corpus: each file gives its expected error or mesh") {
  const auto manifest = load_manifest();
  const auto dir = arapedit::test::test_data("bad_input");
  REQUIRE(manifest.size() >= 40);

  // Every file in the folder is in the manifest and vice versa (so no case is forgotten).
  std::set<std::string> on_disk;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::string n = e.path().filename().string();
    if (n != "expected.txt" && n != "generate_corpus.py") on_disk.insert(n);
  }
  std::set<std::string> listed;
  for (const auto& [name, _] : manifest) listed.insert(name);
  CHECK(on_disk == listed);

  std::size_t ok = 0, errors = 0, max_peak = 0;
  std::string max_peak_name;
  for (const auto& [name, want] : manifest) {
    const auto path = dir / name;
    CAPTURE(name);
    Outcome got = read(path);
    CAPTURE(got.message);
    CHECK(got.kind == want.kind);
    if (want.kind == "OK") {
      ++ok;
      int v = 0, f = 0;
      REQUIRE(std::sscanf(want.detail.c_str(), "V=%d F=%d", &v, &f) == 2);
      CHECK(got.mesh.num_vertices() == v);
      CHECK(got.mesh.num_faces() == f);
      CHECK_NOTHROW(arapedit::validate_mesh(got.mesh));
    } else {
      ++errors;
      if (want.detail[0] == ':') {
        CHECK(got.message.find(path.string() + want.detail) == 0);
      } else {
        CHECK(got.message.find(path.string()) == 0);
        CHECK(got.message.find(want.detail) != std::string::npos);
      }
    }
    // Memory: at most 64x the file size plus 256 KiB of fixed overhead (streams, tinyobj).
    const std::size_t size = std::filesystem::file_size(path);
    if (arapedit::test::kCountsAllocations) CHECK(got.peak_bytes <= 64 * size + 256 * 1024);
    if (got.peak_bytes > max_peak) {
      max_peak = got.peak_bytes;
      max_peak_name = name;
    }
  }
  MESSAGE("corpus: " << manifest.size() << " files, " << ok << " valid, " << errors << " rejected; largest heap peak "
                     << max_peak << " bytes (" << max_peak_name << ")");
}

TEST_CASE("every prefix of a valid OBJ, OFF and PLY file is rejected cleanly or reads as a valid mesh") {
  const auto dir = arapedit::test::test_data("bad_input");
  const auto out = arapedit::test::scratch_dir("truncation_sweep");
  for (const char* name : {"obj_quads_and_ngon.obj", "off_comments_everywhere.off", "off_coff_rgba.off",
                           "ply_extra_elements_and_properties.ply", "ply_one_triangle_binary.ply"}) {
    CAPTURE(name);
    const std::string full = arapedit::test::read_file_bytes(dir / name);
    const auto ext = std::filesystem::path(name).extension().string();
    for (std::size_t n = 0; n < full.size(); ++n) {
      const auto p = out / std::string("prefix").append(ext);
      {
        std::ofstream f(p, std::ios::binary);
        f.write(full.data(), static_cast<std::streamsize>(n));
      }
      CAPTURE(n);
      check_safe(read(p));
    }
  }
}

TEST_CASE("deterministic byte corruption of valid files never escapes as a crash or a bad mesh") {
  const auto dir = arapedit::test::test_data("bad_input");
  const auto out = arapedit::test::scratch_dir("corruption_sweep");
  std::mt19937 rng(12345);
  const char alphabet[] = "0123456789-+.eE /#\n\r\tnaif\xff";
  std::size_t rejected = 0, accepted = 0;
  for (const char* name : {"obj_quads_and_ngon.obj", "off_coff_rgba.off", "ply_extra_elements_and_properties.ply",
                           "ply_one_triangle_binary.ply", "obj_negative_ok.obj"}) {
    const std::string full = arapedit::test::read_file_bytes(dir / name);
    const auto ext = std::filesystem::path(name).extension().string();
    for (int trial = 0; trial < 400; ++trial) {
      std::string s = full;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = rng() % s.size();
        switch (rng() % 3) {
          case 0: s[at] = alphabet[rng() % (sizeof(alphabet) - 1)]; break;
          case 1: s[at] = static_cast<char>(rng() % 256); break;
          default: s.erase(at, 1 + rng() % 3); break;
        }
        if (s.empty()) s.push_back('x');
      }
      const auto p = out / std::string("corrupt").append(ext);
      {
        std::ofstream f(p, std::ios::binary);
        f << s;
      }
      Outcome o = read(p);
      CAPTURE(name);
      CAPTURE(trial);
      check_safe(o);
      (o.kind == "OK" ? accepted : rejected) += 1;
    }
  }
  MESSAGE("corruption sweep: " << rejected << " rejected, " << accepted << " still valid");
  CHECK(rejected > 0);
}

TEST_CASE("read_mesh_from_buffer (the fuzzers' entry point) agrees with read_mesh on every corpus file") {
  const auto dir = arapedit::test::test_data("bad_input");
  std::size_t compared = 0;
  for (const auto& [name, want] : load_manifest()) {
    const auto path = dir / name;
    CAPTURE(name);
    const Outcome from_file = read(path);
    Outcome from_buffer;
    try {
      from_buffer.mesh = arapedit::read_mesh_from_buffer(arapedit::test::read_file_bytes(path), path);
      from_buffer.kind = "OK";
    } catch (const arapedit::InvalidInputError& e) {
      from_buffer.kind = "InvalidInputError";
      from_buffer.message = e.what();
    } catch (const std::exception& e) {
      from_buffer.kind = "other";
      from_buffer.message = e.what();
    }
    CHECK(from_buffer.kind == from_file.kind);
    CHECK(from_buffer.message == from_file.message);
    if (from_file.kind == "OK" && from_buffer.kind == "OK") {
      CHECK(from_buffer.mesh.V == from_file.mesh.V);
      CHECK(from_buffer.mesh.F == from_file.mesh.F);
    }
    ++compared;
  }
  CHECK(compared >= 40);
}

TEST_CASE("a huge file of binary junk named as a text mesh is refused from its first bytes, not read whole") {
  const auto dir = arapedit::test::scratch_dir("junk_start");
  for (const char* name : {"junk.obj", "junk.off", "junk.ply"}) {
    CAPTURE(name);
    const auto path = dir / name;
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.seekp((std::streamoff{256} << 20) - 1);  // 256 MiB, sparse: all NUL bytes
      out.put('\0');
    }
    arapedit::test::AllocationPeak peak;
    const std::string at_line_1 = path.string() + ":1: ";
    CHECK_THROWS_WITH_AS(arapedit::read_mesh(path), doctest::Contains(at_line_1.c_str()), arapedit::InvalidInputError);
    // The first 64 KiB and what their parse takes, not the 256 MiB a whole read would hold.
    if (arapedit::test::kCountsAllocations) CHECK(peak.bytes() < std::size_t{8} << 20);
    // The message is the whole file's parse's: the same as from the bytes in memory.
    std::string bytes(std::size_t{1} << 16, '\0');
    try {
      (void)arapedit::read_mesh_from_buffer(bytes, path);
      FAIL("the junk was read as a mesh");
    } catch (const arapedit::InvalidInputError& from_buffer) {
      const std::string expected = from_buffer.what();
      CHECK_THROWS_WITH_AS(arapedit::read_mesh(path), expected.c_str(), arapedit::InvalidInputError);
    }
    std::filesystem::remove(path);
  }
}

TEST_CASE("a NUL byte anywhere in a text mesh, comments included, is refused naming its line, before or past 64 KiB") {
  const auto dir = arapedit::test::scratch_dir("nul_anywhere");
  const std::string tetra = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n";
  for (const std::size_t padding : {std::size_t{0}, std::size_t{65530}, std::size_t{70000}}) {
    CAPTURE(padding);
    // Comment lines first (the NUL's line then crosses 64 KiB for the middle case), then the NUL in a comment.
    std::string text = "OFF\n";
    for (std::size_t i = 0; i < padding / 10; ++i) text += "# padding\n";
    const auto nul_line = 1 + std::count(text.begin(), text.end(), '\n');
    text += "# comment " + std::string(1, '\0') + " here\n" + tetra.substr(4);
    const auto path = dir / "t.off";
    { std::ofstream(path, std::ios::binary) << text; }
    const std::string expected =
        path.string() + ":" + std::to_string(nul_line) + ": NUL byte: this is binary data, not an OFF text file";
    CHECK_THROWS_WITH_AS(arapedit::read_mesh(path), expected.c_str(), arapedit::InvalidInputError);
    CHECK_THROWS_WITH_AS(arapedit::read_mesh_from_buffer(text, path), expected.c_str(), arapedit::InvalidInputError);
  }
  // Without it the same file reads.
  const auto path = dir / "ok.off";
  { std::ofstream(path, std::ios::binary) << tetra; }
  CHECK(arapedit::read_mesh(path).num_vertices() == 4);
}
