// The benchmark's instruments: the peer-process runner (input, requests, failures, and the
// per-process peak memory it reports) and the convergence / strain metrics.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_metrics.h"
#include "bench/bench_scenario.h"
#include "bench/child_process.h"
#include "bench/peer_input.h"
#include "bench/text_format.h"
#include "test_support.h"

using namespace arapedit::bench;

namespace {

/// Starts tests/peer/peer_process_fixture.cpp in `role`.
ChildOutcome run_fixture(const std::string& role, const std::vector<char>& input = {},
                         const RequestHandler& serve = {}) {
  return run_in_new_process({ARAPEDIT_PEER_PROCESS_FIXTURE, role}, input, serve);
}

}  // namespace

TEST_CASE("a new process gets its input, and its requests are answered") {
  ByteWriter input;
  input.put_i64(21);
  const auto outcome = run_fixture("request", input.bytes(), [](const std::vector<char>& message, std::size_t header_size) {
    std::vector<char> header(message.begin(), message.begin() + static_cast<std::ptrdiff_t>(header_size));
    ByteReader r(header);
    const auto k = r.get_i64();
    double payload[2];
    std::memcpy(payload, message.data() + header_size, sizeof payload);
    ByteWriter w;
    w.put_f64(static_cast<double>(k) * (payload[0] + payload[1]));
    return w.bytes();
  });
  REQUIRE_MESSAGE(outcome.ok, outcome.error);
  ByteReader r(outcome.result);
  CHECK(r.get_f64() == 84.0);
  CHECK(r.get_string() == "done");
  CHECK_THROWS_AS(r.get_f64(), std::runtime_error);  // nothing more: truncation is detected
}

TEST_CASE("a failing, crashing or missing peer process is reported, never fatal to the parent") {
  const auto thrown = run_fixture("throw");
  CHECK_FALSE(thrown.ok);
  CHECK(thrown.error == "peer broke");
  const auto crashed = run_fixture("abort");
  CHECK_FALSE(crashed.ok);
  CHECK(crashed.error.find("signal") != std::string::npos);
  // The parent's handler failing kills the waiting child instead of hanging.
  const auto refused = run_fixture("request-only", {}, [](const std::vector<char>&, std::size_t) -> std::vector<char> {
    throw std::runtime_error("no");
  });
  CHECK_FALSE(refused.ok);
  CHECK(refused.error.find("no") != std::string::npos);
  const auto missing = run_in_new_process({"/nonexistent/arapedit", "x"}, std::vector<char>(1 << 20));
  CHECK_FALSE(missing.ok);
  CHECK(missing.error.find("could not be started (/nonexistent/arapedit)") != std::string::npos);
  // Started by hand, without the benchmark's pipes, the program says so and fails.
  CHECK(std::system((std::string(ARAPEDIT_PEER_PROCESS_FIXTURE) + " small 3>&- 4>&- 2>/dev/null").c_str()) != 0);
}

TEST_CASE("peak memory is the peer's own: a 256 MiB allocation, not the parent's memory or the input") {
  // The parent holds 128 MiB of touched memory: a new process does not have it at all.
  std::vector<char> parent_block(128u << 20, 1);
  const auto small = run_fixture("small");
  const auto big = run_fixture("big");
  const auto marked = run_fixture("marked");
  const auto decoded = run_fixture("decode", std::vector<char>(96u << 20, 2));
  // A smaller input stays in the heap when freed under arapedit's malloc tunables (which a peer
  // process inherits): the peer's next allocation must not reuse it unseen.
  const char* tunables = "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456";
  REQUIRE(::setenv("GLIBC_TUNABLES", tunables, 1) == 0);
  const auto decoded_small = run_fixture("decode", std::vector<char>(8u << 20, 3));
  ::unsetenv("GLIBC_TUNABLES");
  REQUIRE_MESSAGE(decoded_small.ok, decoded_small.error);
  REQUIRE_MESSAGE(small.ok, small.error);
  REQUIRE_MESSAGE(big.ok, big.error);
  REQUIRE_MESSAGE(marked.ok, marked.error);
  REQUIRE_MESSAGE(decoded.ok, decoded.error);
  CHECK(parent_block[4096] == 1);
  CHECK(decoded.result == std::vector<char>{2, 1});
  CHECK(decoded_small.result == std::vector<char>{3, 1});
  if (!big.peak_reset) {
    MESSAGE("this kernel refused /proc/self/clear_refs; peaks include the input");
    return;
  }
  CHECK(small.baseline_rss_bytes < (64ll << 20));      // nothing of the parent's 128 MiB
  CHECK(decoded.baseline_rss_bytes >= (96ll << 20));   // the decoded input is the baseline's
  CHECK(decoded.peer_peak_bytes() >= (90ll << 20));    // the block touched after it is the peer's
  CHECK(decoded_small.peer_peak_bytes() >= (7ll << 20));
  CHECK(big.peer_peak_bytes() >= (250ll << 20));
  CHECK(marked.peer_peak_bytes() < (64ll << 20));
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  // Upper bounds only without sanitizers, whose shadow memory is charged to the child too.
  CHECK(small.peer_peak_bytes() < (16ll << 20));
  CHECK(decoded.peer_peak_bytes() < (96ll << 20) + (16ll << 20));
  CHECK(big.peer_peak_bytes() < (256ll << 20) + (16ll << 20));
#endif
}

TEST_CASE("a peer's input arrives whole: every scenario field and option") {
  BenchScenario scenario = make_smoke_scenario();
  scenario.cgal_iteration_cap = 123;
  PeerRunOptions options;  // every field away from its default
  options.max_iterations = 77;
  options.tolerance = 3.5e-7;
  options.settings.energy = arapedit::EnergyVariant::r_ring;
  options.settings.weights = arapedit::WeightPolicy::raw;
  options.settings.sr_alpha = 0.125;
  options.settings.ring_radius = 3;
  options.settings.vertex_ring_radius = {1, 2, 3};
  options.settings.material_lambda = 4.5;
  options.settings.vertex_stiffness = {0.5, 2.0};
  options.settings.threads = 1;
  options.anderson_history = 7;
  options.cgal_energy = arapedit::peer::PeerEnergy::sr_arap;
  options.cgal_max_iterations = 9;
  options.cgal_back_to_back = 2;
  options.cgal_split = false;
  REQUIRE_FALSE(options == PeerRunOptions{});
  const std::vector<char> bytes = encode_peer_input(scenario, options);
  const PeerInput in = decode_peer_input(bytes);
  CHECK(in.options == options);
  CHECK(in.scenario.name == scenario.name);
  CHECK(in.scenario.description == scenario.description);
  CHECK(in.scenario.cgal_iteration_cap == 123);
  CHECK(in.scenario.mesh.V == scenario.mesh.V);
  CHECK(in.scenario.mesh.F == scenario.mesh.F);
  CHECK(in.scenario.fixed == scenario.fixed);
  CHECK(in.scenario.handles == scenario.handles);
  CHECK(in.scenario.handle_targets == scenario.handle_targets);
  // Truncated or padded bytes are refused, not read as something else.
  CHECK_THROWS_AS(decode_peer_input(std::vector<char>(bytes.begin(), bytes.end() - 1)), std::runtime_error);
  std::vector<char> padded = bytes;
  padded.push_back(0);
  CHECK_THROWS_AS(decode_peer_input(padded), std::runtime_error);
}

TEST_CASE("convergence metrics follow their definitions") {
  const std::vector<double> E = {100.0, 50.0, 40.0, 39.99, 39.9899, 39.98989};
  CHECK(iterations_to_relative_change(E, 1e-3) == 3);   // |40 - 39.99| / 40 = 2.5e-4
  CHECK(iterations_to_relative_change(E, 1e-9) == -1);
  CHECK(iterations_to_relative_change({5.0, 6.0, 6.0}, 1e-3) == 2);  // a rise is a change too
  CHECK(iterations_to_within(E, 39.98989, 1e-3) == 2);   // 40 <= 1.001 × 39.98989
  CHECK(iterations_to_within(E, 39.98989, 1e-6) == 4);
  CHECK(iterations_to_within(E, 10.0, 1e-3) == -1);
  CHECK(iterations_to_within(E, 200.0, 1e-3) == 0);
  const std::vector<double> t = {9.0, 1.0, 3.0, 2.0};
  CHECK(time_of_first(t, 2) == 10.0);
  CHECK(time_of_first(t, 10) == 15.0);
  CHECK(time_of_first(t, 0) == 0.0);
  CHECK(warm_median(t) == 2.0);  // the cold first iteration is left out
  CHECK(warm_median({4.0}) == 4.0);
  CHECK(warm_median({}) == 0.0);
  CHECK(sum_of({{1, 2}, {3, 4}, {5, 6}}) == std::vector<double>{9, 12});
  CHECK(sum_of({{1, 2}, {3, 4}, {5, 6}, {0.5, 0.25}}) == std::vector<double>{9.5, 12.25});
  CHECK(sum_of({{1}, {3, 4}, {5, 6}}).empty());
}

TEST_CASE("median_of: the middle sample, the mean of the middle two for an even count") {
  CHECK(median_of({}) == 0.0);
  CHECK(median_of({0.3}) == 0.3);
  CHECK(median_of({0.9, 0.1, 0.2}) == 0.2);           // a slow outlier does not move it
  CHECK(median_of({0.4, 0.1, 0.2, 0.3}) == doctest::Approx(0.25));
  CHECK(warm_median({5.0, 1.0, 3.0, 2.0}) == 2.0);  // the cold first one left out
}

TEST_CASE("max edge strain: zero at rest, the stretch factor minus one when stretched") {
  const auto m = arapedit::test::make_grid(4, 3, 3.0, 2.0);
  CHECK(max_edge_strain(m.V, m.V, m.F) == doctest::Approx(0.0));
  Eigen::MatrixX3d s = m.V;
  s.col(0) *= 1.5;
  CHECK(max_edge_strain(m.V, s, m.F) == doctest::Approx(0.5));
  s = 0.5 * m.V;
  CHECK(max_edge_strain(m.V, s, m.F) == doctest::Approx(-0.5));
}

TEST_CASE("the smoke scenario follows the benchmark rule") {
  const BenchScenario s = make_smoke_scenario();
  const int n = s.mesh.num_vertices();
  const int count = static_cast<int>(std::ceil(0.05 * n));
  CHECK(static_cast<int>(s.fixed.size()) == count);
  CHECK(static_cast<int>(s.handles.size()) == count);
  REQUIRE(s.handle_targets.rows() == count);
  double max_fixed_y = -1e30, min_handle_y = 1e30;
  for (int v : s.fixed) max_fixed_y = std::max(max_fixed_y, s.mesh.V(v, 1));
  for (int v : s.handles) min_handle_y = std::min(min_handle_y, s.mesh.V(v, 1));
  CHECK(max_fixed_y < min_handle_y);
  // The handles move by 0.25 × the bbox diagonal along +x (their centroid does, exactly).
  Eigen::RowVector3d rest_centroid = Eigen::RowVector3d::Zero(), target_centroid = Eigen::RowVector3d::Zero();
  for (std::size_t k = 0; k < s.handles.size(); ++k) {
    rest_centroid += s.mesh.V.row(s.handles[k]);
    target_centroid += s.handle_targets.row(static_cast<Eigen::Index>(k));
  }
  const Eigen::RowVector3d shift = (target_centroid - rest_centroid) / static_cast<double>(count);
  const double diagonal = (s.mesh.V.colwise().maxCoeff() - s.mesh.V.colwise().minCoeff()).norm();
  CHECK(shift.x() == doctest::Approx(0.25 * diagonal));
  CHECK(std::abs(shift.y()) < 1e-9);
}

TEST_CASE("text formatting") {
  CHECK(count_text(1234567) == "1,234,567");
  CHECK(count_text(-1000) == "-1,000");
  CHECK(count_text(999) == "999");
  CHECK(seconds_text(0.0553) == "55.3 ms");
  CHECK(seconds_text(12.34) == "12.3 s");
  CHECK(bytes_text(81.5 * 1024 * 1024) == "81.5 MiB");
}
