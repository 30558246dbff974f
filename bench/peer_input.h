#pragma once
// What the benchmark sends a peer process (bench/peer_run.h): the scenario and the run's
// options, as bytes through the pipe. Every field the peers read must travel, or the peer
// process would silently run with a default; the round-trip test compares them all.
// Thread-safety: pure functions.
#include <vector>

#include "bench/bench_scenario.h"
#include "bench/peer_run.h"

namespace arapedit::bench {

struct PeerInput {
  BenchScenario scenario;  ///< the mesh's V and F only (no attributes: the peers read none)
  PeerRunOptions options;
};

std::vector<char> encode_peer_input(const BenchScenario& scenario, const PeerRunOptions& options);

/// \throw std::runtime_error for truncated or surplus bytes; InvalidInputError for an unknown energy or
///        weight policy name.
PeerInput decode_peer_input(const std::vector<char>& bytes);

}  // namespace arapedit::bench
