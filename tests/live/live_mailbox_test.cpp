// LiveMailbox: latest wins, structure makes pending targets stale, the interrupt flag, and the
// blocking modes of take() (no timing assumptions: threads hand over through the mailbox).
#include <doctest/doctest.h>

#include <atomic>
#include <memory>
#include <thread>

#include "geometry/errors.h"
#include "live/live_mailbox.h"

namespace {

arapedit::StructuralChange structure_with(int k) {
  auto mesh = std::make_shared<arapedit::Mesh>();
  mesh->V = Eigen::MatrixX3d::Zero(10, 3);
  mesh->F = Eigen::MatrixX3i::Zero(1, 3);
  arapedit::StructuralChange change;
  change.mesh = mesh;
  for (int i = 0; i < k; ++i) change.constrained.push_back(i);
  return change;
}

arapedit::TargetUpdate update(int k, double value, std::uint64_t generation) {
  arapedit::TargetUpdate u;
  u.targets = Eigen::MatrixX3d::Constant(k, 3, value);
  u.generation = generation;
  return u;
}

}  // namespace

TEST_CASE("mailbox: targets need a structure first and must match its constrained count") {
  arapedit::LiveMailbox mailbox;
  CHECK_THROWS_AS(mailbox.post_targets(update(2, 0.0, 1)), arapedit::InvalidInputError);
  mailbox.post_structure(structure_with(2));
  CHECK_THROWS_WITH_AS(mailbox.post_targets(update(3, 0.0, 1)),
                       doctest::Contains("3 rows but the newest structural change constrains 2"),
                       arapedit::InvalidInputError);
  CHECK_NOTHROW(mailbox.post_targets(update(2, 0.0, 1)));
}

TEST_CASE("mailbox: a burst of 100 target posts leaves only the last one") {
  arapedit::LiveMailbox mailbox;
  mailbox.post_structure(structure_with(2));
  (void)mailbox.take(arapedit::LiveMailbox::Wait::no);
  for (int g = 1; g <= 100; ++g) mailbox.post_targets(update(2, g, static_cast<std::uint64_t>(g)));
  CHECK(mailbox.interrupt_flag()->load());
  auto mail = mailbox.take(arapedit::LiveMailbox::Wait::no);
  REQUIRE(mail.targets);
  CHECK(mail.targets->generation == 100);
  CHECK(mail.targets->targets(1, 2) == 100.0);
  CHECK_FALSE(mail.structure);
  CHECK_FALSE(mail.stop);
  CHECK_FALSE(mailbox.interrupt_flag()->load());  // cleared by the take
  const auto counters = mailbox.counters();
  CHECK(counters.target_posts == 100);
  CHECK(counters.targets_superseded == 99);
  // Nothing left.
  auto empty = mailbox.take(arapedit::LiveMailbox::Wait::no);
  CHECK_FALSE(empty.targets);
  CHECK_FALSE(empty.structure);
}

TEST_CASE("mailbox: a structural change supersedes the previous one and drops stale targets") {
  arapedit::LiveMailbox mailbox;
  mailbox.post_structure(structure_with(2));
  mailbox.post_targets(update(2, 1.0, 1));
  mailbox.post_structure(structure_with(4));
  auto mail = mailbox.take(arapedit::LiveMailbox::Wait::no);
  REQUIRE(mail.structure);
  CHECK(mail.structure->constrained.size() == 4);
  CHECK_FALSE(mail.targets);  // meant for the 2-vertex set
  const auto counters = mailbox.counters();
  CHECK(counters.structures_superseded == 1);
  CHECK(counters.targets_dropped_by_structure == 1);
  // Targets posted after the structure travel with it.
  mailbox.post_structure(structure_with(3));
  mailbox.post_targets(update(3, 2.0, 7));
  mail = mailbox.take(arapedit::LiveMailbox::Wait::no);
  REQUIRE(mail.structure);
  REQUIRE(mail.targets);
  CHECK(mail.targets->generation == 7);
}

TEST_CASE("mailbox: a settled worker wakes on a post, and wait_until_settled sees it settle") {
  arapedit::LiveMailbox mailbox;
  mailbox.post_structure(structure_with(1));
  std::atomic<std::uint64_t> got{0};
  std::jthread worker([&] {
    (void)mailbox.take(arapedit::LiveMailbox::Wait::no);  // the structure
    for (;;) {
      auto mail = mailbox.take(arapedit::LiveMailbox::Wait::settled);
      if (mail.stop) return;
      if (mail.targets) got = mail.targets->generation;
    }
  });
  REQUIRE(mailbox.wait_until_settled(std::chrono::seconds(30)));
  mailbox.post_targets(update(1, 0.0, 42));
  REQUIRE(mailbox.wait_until_settled(std::chrono::seconds(30)));
  CHECK(got.load() == 42);
  mailbox.request_stop();
  worker.join();
  CHECK_FALSE(mailbox.wait_until_settled(std::chrono::seconds(1)));  // stopped: never settled
  auto mail = mailbox.take(arapedit::LiveMailbox::Wait::settled);  // does not block after stop
  CHECK(mail.stop);
  CHECK(mailbox.interrupt_flag()->load());  // stays raised, so a solve stops at once
}

TEST_CASE("mailbox: a worker busy waiting (factorizing) is not settled; wake() releases it") {
  arapedit::LiveMailbox mailbox;
  std::atomic<bool> woke{false};
  std::jthread worker([&] {
    auto mail = mailbox.take(arapedit::LiveMailbox::Wait::while_busy);
    woke = !mail.stop && !mail.targets && !mail.structure;
  });
  // Whether or not the worker is already waiting, it is busy, never settled.
  CHECK_FALSE(mailbox.wait_until_settled(std::chrono::milliseconds(50)));
  mailbox.wake();
  worker.join();
  CHECK(woke.load());
}
