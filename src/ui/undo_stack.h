#pragma once
// UndoStack<State>: linear undo/redo history of whole document states (snapshots), with a
// label per entry for the history panel and a "saved" marker for the unsaved-changes test.
// Snapshots keep the model simple and every edit undoable; State should share its heavy
// immutable parts (e.g. through shared_ptr<const ...>) so that a snapshot is cheap.
//
// Entry 0 is the state the document was opened in. push() records the state after an edit and
// discards the redo branch; amend() replaces the newest entry (a drag is one entry, however many
// frames it lasts). When more than `capacity` entries exist the oldest is dropped.
// Thread-safety: not synchronised; use from one thread (the UI thread).
#include <cstddef>
#include <deque>
#include <stdexcept>
#include <string>
#include <utility>

#include "geometry/errors.h"

namespace arapedit::ui {

template <class State>
class UndoStack {
 public:
  /// \throw InvalidInputError if capacity < 2.
  explicit UndoStack(State initial, std::string label = "Open", std::size_t capacity = 256)
      : capacity_(capacity) {
    if (capacity < 2) throw InvalidInputError("undo stack: capacity must be at least 2");
    entries_.push_back({std::move(label), std::move(initial)});
  }

  /// Records `state` as the result of the edit `label`; the redo branch is discarded.
  void push(std::string label, State state) {
    entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(index_ + 1), entries_.end());
    if (saved_ > static_cast<long>(index_)) saved_ = -1;  // the saved state was in the redo branch
    entries_.push_back({std::move(label), std::move(state)});
    ++index_;
    if (entries_.size() > capacity_) {
      entries_.pop_front();
      --index_;
      saved_ = saved_ > 0 ? saved_ - 1 : -1;
    }
  }

  /// Replaces the current entry's state (and label when given) without adding an entry.
  void amend(State state, std::string label = {}) {
    Entry& e = entries_[index_];
    e.state = std::move(state);
    if (!label.empty()) e.label = std::move(label);
    if (saved_ == static_cast<long>(index_)) saved_ = -1;
  }

  /// The current entry's state, for data that is not an edit (it keeps the saved marker).
  [[nodiscard]] State& current_for_annotation() { return entries_[index_].state; }
  /// Calls f(State&) on every entry, oldest first (annotations only, as above).
  template <class F>
  void for_each_state(F&& f) {
    for (Entry& e : entries_) f(e.state);
  }
  [[nodiscard]] bool can_undo() const { return index_ > 0; }
  [[nodiscard]] bool can_redo() const { return index_ + 1 < entries_.size(); }

  /// Steps back one entry and returns the state to show. \throw InvalidInputError if none.
  const State& undo() {
    if (!can_undo()) throw InvalidInputError("undo stack: nothing to undo");
    return entries_[--index_].state;
  }
  /// Steps forward one entry. \throw InvalidInputError if none.
  const State& redo() {
    if (!can_redo()) throw InvalidInputError("undo stack: nothing to redo");
    return entries_[++index_].state;
  }
  /// Moves to entry `index` (history panel click). \throw InvalidInputError if out of range.
  const State& jump_to(std::size_t index) {
    if (index >= entries_.size()) {
      throw InvalidInputError("undo stack: entry " + std::to_string(index) + " does not exist");
    }
    index_ = index;
    return entries_[index_].state;
  }

  /// Forgets all history: `state` becomes entry 0 and is marked saved.
  void reset(State state, std::string label = "Open") {
    entries_.clear();
    entries_.push_back({std::move(label), std::move(state)});
    index_ = 0;
    saved_ = 0;
  }

  void mark_saved() { saved_ = static_cast<long>(index_); }
  /// True when the current entry differs from the last saved (or opened) one.
  [[nodiscard]] bool modified() const { return saved_ != static_cast<long>(index_); }

  [[nodiscard]] const State& current() const { return entries_[index_].state; }
  [[nodiscard]] std::size_t index() const { return index_; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] const std::string& label(std::size_t i) const { return entries_.at(i).label; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  struct Entry {
    std::string label;
    State state;
  };
  std::deque<Entry> entries_;
  std::size_t index_ = 0;
  long saved_ = 0;  ///< entry index matching the file on disk, −1 when none does
  std::size_t capacity_;
};

}  // namespace arapedit::ui
