#include "live/live_mailbox.h"

#include <string>
#include <utility>

#include "geometry/errors.h"

namespace arapedit {

void LiveMailbox::post_targets(TargetUpdate update) {
  update.posted_at = LiveClock::now();
  {
    std::lock_guard lock(mutex_);
    if (!latest_constrained_count_) {
      throw InvalidInputError("post_targets: no structural change (mesh and constrained vertices) "
                              "was posted yet");
    }
    if (static_cast<std::size_t>(update.targets.rows()) != *latest_constrained_count_) {
      throw InvalidInputError("post_targets: targets has " +
                              std::to_string(update.targets.rows()) +
                              " rows but the newest structural change constrains " +
                              std::to_string(*latest_constrained_count_) + " vertices");
    }
    ++counters_.target_posts;
    update.post_sequence = counters_.target_posts;
    if (targets_) ++counters_.targets_superseded;
    targets_ = std::move(update);
    settled_ = false;
    interrupt_.store(true, std::memory_order_release);
  }
  mail_cv_.notify_one();
}

void LiveMailbox::post_structure(StructuralChange change) {
  change.posted_at = LiveClock::now();
  {
    std::lock_guard lock(mutex_);
    ++counters_.structure_posts;
    if (structure_) ++counters_.structures_superseded;
    if (targets_) {
      ++counters_.targets_dropped_by_structure;
      targets_.reset();
    }
    latest_constrained_count_ = change.constrained.size();
    structure_ = std::move(change);
    settled_ = false;
    interrupt_.store(true, std::memory_order_release);
  }
  mail_cv_.notify_one();
}

void LiveMailbox::wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
    settled_ = false;
  }
  mail_cv_.notify_one();
}

void LiveMailbox::request_stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    settled_ = false;
    interrupt_.store(true, std::memory_order_release);
    stop_flag_.store(true, std::memory_order_release);
  }
  mail_cv_.notify_all();
  settled_cv_.notify_all();
}

bool LiveMailbox::has_mail_locked() const { return stop_ || woken_ || structure_ || targets_; }

LiveMailbox::Mail LiveMailbox::take(Wait wait) {
  std::unique_lock lock(mutex_);
  if (wait != Wait::no && !has_mail_locked()) {
    if (wait == Wait::settled) {
      settled_ = true;
      settled_cv_.notify_all();
    }
    mail_cv_.wait(lock, [this] { return has_mail_locked(); });
  }
  settled_ = false;
  Mail mail;
  mail.stop = stop_;
  mail.structure = std::exchange(structure_, std::nullopt);
  mail.targets = std::exchange(targets_, std::nullopt);
  woken_ = false;
  // Cleared under the mutex: a post after this point raises it again and is seen by the solve.
  interrupt_.store(stop_, std::memory_order_release);
  return mail;
}

std::optional<TargetUpdate> LiveMailbox::peek_targets(std::uint64_t newer_than) const {
  std::lock_guard lock(mutex_);
  if (stop_ || structure_ || !targets_ || targets_->post_sequence <= newer_than) return std::nullopt;
  return targets_;
}

bool LiveMailbox::wait_until_settled(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(mutex_);
  settled_cv_.wait_for(lock, timeout, [this] { return stop_ || (settled_ && !has_mail_locked()); });
  return settled_ && !stop_ && !has_mail_locked();
}

LiveMailbox::Counters LiveMailbox::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace arapedit
