// The program the child-process tests start with run_in_new_process: its one argument picks a
// peer's behaviour (answer, fail, crash, allocate), so the tests can check what the parent
// sees of each.
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/child_process.h"

using namespace arapedit::bench;

namespace {

/// Touches every page of `bytes` fresh bytes and returns one of them (so nothing is optimised out).
char touch_block(std::size_t bytes) {
  std::vector<char> block(bytes);
  for (std::size_t i = 0; i < block.size(); i += 4096) block[i] = 1;
  return block[4096];
}

std::vector<char> run_role(const std::string& role, std::vector<char>& input, ChildChannel& channel) {
  if (role == "request") {  // asks the parent for k × (1.5 + 2.5), k from the input
    ByteReader in(input);
    ByteWriter header;
    header.put_i64(in.get_i64());
    const double payload[2] = {1.5, 2.5};
    const std::vector<char> reply = channel.request(header.bytes(), payload, sizeof payload);
    ByteReader r(reply);
    ByteWriter w;
    w.put_f64(r.get_f64());
    w.put_string("done");
    return std::move(w.bytes());
  }
  if (role == "throw") throw std::runtime_error("peer broke");
  if (role == "abort") std::abort();
  if (role == "request-only") {
    channel.request({});
    return {};
  }
  if (role == "small") return std::vector<char>(16, 0);
  if (role == "big") return {touch_block(256u << 20)};
  if (role == "marked") {  // what the body does after mark_peak is not charged
    channel.mark_peak();
    return {touch_block(128u << 20)};
  }
  if (role == "decode") {  // keeps a decoded copy of its input (the baseline's), then works
    std::vector<char> decoded(input.begin(), input.end());
    const std::size_t size = input.size();
    std::vector<char>().swap(input);
    channel.start_measuring();
    return {decoded[decoded.size() / 2], touch_block(size)};  // as much again: the peer's own
  }
  throw std::runtime_error("unknown role " + role);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string role = argv[1];
  return run_as_new_process([&](std::vector<char>& input, ChildChannel& channel) { return run_role(role, input, channel); });
}
