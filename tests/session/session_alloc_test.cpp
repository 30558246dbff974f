// Issue 9's allocation bound for the session reader and the selection importers: loading any
// corpus file, or a large valid one, never holds more heap than a small multiple of the file
// size. This binary links allocation_counter.cpp, which replaces the global operator new, to
// measure the peak of live heap bytes (Eigen uses malloc and is not counted). Under sanitizers
// the bound is not checked.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "geometry/errors.h"
#include "session/dmat_import.h"
#include "session/session.h"
#include "allocation_counter.h"
#include "test_support.h"

namespace {

using namespace arapedit;

constexpr std::size_t kFactor = 32;  // measured worst: ~23x, for a list of 2-byte indices
constexpr std::size_t kSlack = 256 * 1024;

template <typename F>
std::size_t peak_of(F&& f) {
  const arapedit::test::AllocationPeak peak;
  try {
    f();
  } catch (const InvalidInputError&) {
  } catch (const IOError&) {
  }
  return peak.bytes();
}

}  // namespace

TEST_CASE("session reader: heap peak is bounded by the file size on every corpus file") {
  std::ifstream manifest(test::test_data("sessions/MANIFEST.txt"));
  std::size_t files = 0, worst = 0;
  std::string worst_name;
  for (std::string line; std::getline(manifest, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::string name = line.substr(0, line.find('\t'));
    const auto path = test::test_data("sessions/" + name);
    const std::size_t size = std::filesystem::file_size(path);
    const std::size_t peak = peak_of([&] { load_session(path); });
    CAPTURE(name);
    if (arapedit::test::kCountsAllocations) CHECK(peak <= kFactor * size + kSlack);
    if (peak > worst) {
      worst = peak;
      worst_name = name;
    }
    ++files;
  }
  CHECK(files >= 90);
  MESSAGE(files << " corpus files; largest heap peak " << worst << " bytes (" << worst_name << ")");
}

TEST_CASE("session reader: a large valid session and a hostile index list stay within the bound") {
  const auto dir = test::scratch_dir("session_alloc_large");
  std::ofstream(dir / "m.obj") << "v 0 0 0\n";  // load_session only checks the mesh file exists
  const auto write_session = [&](const std::string& name, int vertex_count, const std::string& vertices) {
    std::ostringstream s;
    s << "{\"format\": \"arapedit-session\", \"version\": \"1.0\", \"mesh\": {\"path\": \"m.obj\", \"vertex_count\": "
      << vertex_count << ", \"face_count\": 1, \"hash\": \"0000000000000000\"}, \"groups\": [{\"name\": \"g\", "
      << "\"role\": \"movable\", \"translation\": [0, 0, 0], \"rotation\": {\"w\": 1, \"x\": 0, \"y\": 0, \"z\": 0}, "
      << "\"pivot\": [0, 0, 0], \"vertices\": [" << vertices << "]}]}\n";
    std::ofstream(dir / name) << s.str();
    return dir / name;
  };
  std::string many;
  for (int v = 0; v < 200000; ++v) many += (v ? ", " : "") + std::to_string(v);
  const auto large = write_session("large.json", 200000, many);
  std::size_t peak = peak_of([&] { CHECK(load_session(large).groups[0].vertices.size() == 200000); });
  MESSAGE("200k-vertex group: file " << std::filesystem::file_size(large) << " bytes, heap peak " << peak);
  if (arapedit::test::kCountsAllocations) CHECK(peak <= kFactor * std::filesystem::file_size(large) + kSlack);

  // Densest possible index list ("0,0,0,...": 2 bytes per element), refused as duplicates.
  std::string zeros;
  for (int v = 0; v < 500000; ++v) zeros += v ? ",0" : "0";
  const auto dense = write_session("dense.json", 10, zeros);
  peak = peak_of([&] { CHECK_THROWS_AS(load_session(dense), InvalidInputError); });
  MESSAGE("500k zeros: file " << std::filesystem::file_size(dense) << " bytes, heap peak " << peak);
  if (arapedit::test::kCountsAllocations) CHECK(peak <= kFactor * std::filesystem::file_size(dense) + kSlack);
}

TEST_CASE("dmat reader: a declared 10^9 x 10^9 matrix allocates nothing of that size") {
  const auto dir = test::scratch_dir("session_alloc_dmat");
  std::ofstream(dir / "huge.dmat") << "1000000000 1000000000\n1 2 3\n";
  const std::size_t peak = peak_of([&] { read_dmat_file(dir / "huge.dmat"); });
  if (arapedit::test::kCountsAllocations) CHECK(peak <= kSlack);
}
