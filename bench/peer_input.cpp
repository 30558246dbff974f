#include "bench/peer_input.h"

#include <cstdint>
#include <stdexcept>
#include <utility>

#include "bench/child_process.h"

namespace arapedit::bench {

std::vector<char> encode_peer_input(const BenchScenario& scenario, const PeerRunOptions& options) {
  ByteWriter w;
  w.put_string(scenario.name);
  w.put_string(scenario.description);
  w.put_i64(scenario.cgal_iteration_cap);
  w.put_matrix(scenario.mesh.V);
  w.put_int_matrix(scenario.mesh.F);
  w.put_ints(scenario.fixed);
  w.put_ints(scenario.handles);
  w.put_matrix(scenario.handle_targets);
  w.put_i64(options.max_iterations);
  w.put_f64(options.tolerance);
  const SolverSettings& settings = options.settings;
  w.put_string(to_string(settings.energy));
  w.put_string(to_string(settings.weights));
  w.put_f64(settings.sr_alpha);
  w.put_i64(settings.ring_radius);
  w.put_ints(settings.vertex_ring_radius);
  w.put_f64(settings.material_lambda);
  w.put_doubles(settings.vertex_stiffness);
  w.put_i64(settings.threads);
  w.put_i64(options.anderson_history);
  w.put_i64(static_cast<std::int64_t>(options.cgal_energy));
  w.put_i64(options.cgal_max_iterations);
  w.put_i64(options.cgal_back_to_back);
  w.put_i64(options.cgal_split ? 1 : 0);
  return std::move(w.bytes());
}

PeerInput decode_peer_input(const std::vector<char>& bytes) {
  ByteReader r(bytes);
  PeerInput in;
  in.scenario.name = r.get_string();
  in.scenario.description = r.get_string();
  in.scenario.cgal_iteration_cap = static_cast<int>(r.get_i64());
  in.scenario.mesh.V = r.get_matrix();
  in.scenario.mesh.F = r.get_int_matrix();
  in.scenario.fixed = r.get_ints();
  in.scenario.handles = r.get_ints();
  in.scenario.handle_targets = r.get_matrix();
  in.options.max_iterations = static_cast<int>(r.get_i64());
  in.options.tolerance = r.get_f64();
  SolverSettings& settings = in.options.settings;
  settings.energy = energy_variant_from_string(r.get_string());
  settings.weights = weight_policy_from_string(r.get_string());
  settings.sr_alpha = r.get_f64();
  settings.ring_radius = static_cast<int>(r.get_i64());
  settings.vertex_ring_radius = r.get_ints();
  settings.material_lambda = r.get_f64();
  settings.vertex_stiffness = r.get_doubles();
  settings.threads = static_cast<int>(r.get_i64());
  in.options.anderson_history = static_cast<int>(r.get_i64());
  in.options.cgal_energy = static_cast<peer::PeerEnergy>(r.get_i64());
  in.options.cgal_max_iterations = static_cast<int>(r.get_i64());
  in.options.cgal_back_to_back = static_cast<int>(r.get_i64());
  in.options.cgal_split = r.get_i64() != 0;
  if (!r.at_end()) throw std::runtime_error("bench: a peer's input has bytes this build does not read");
  return in;
}

}  // namespace arapedit::bench
