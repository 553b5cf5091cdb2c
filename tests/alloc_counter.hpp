#pragma once

namespace marl::testing {

// Counts calls of the global operator new (replaced in alloc_counter.cpp for the test program)
// while a scope is active.
class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  long count() const;
};

}  // namespace marl::testing
