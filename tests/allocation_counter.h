#pragma once
// Heap accounting for the tests that bound what a reader allocates on hostile input. A binary
// that compiles allocation_counter.cpp replaces the global operator new with one that keeps the
// live and peak byte counts (Eigen allocates with malloc and is not counted). Sanitizers replace
// operator new themselves, so there the replacement is left out and kCountsAllocations is false.
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ARAPEDIT_COUNTS_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define ARAPEDIT_COUNTS_ALLOCATIONS 0
#endif
#endif
#ifndef ARAPEDIT_COUNTS_ALLOCATIONS
#define ARAPEDIT_COUNTS_ALLOCATIONS 1
#endif

namespace arapedit::test {

inline constexpr bool kCountsAllocations = ARAPEDIT_COUNTS_ALLOCATIONS;

/// The most heap live at once since construction, above what was live then. Not nestable: a
/// second one restarts the peak.
class AllocationPeak {
 public:
  AllocationPeak();
  std::size_t bytes() const;

 private:
  std::size_t base_;
};

}  // namespace arapedit::test
