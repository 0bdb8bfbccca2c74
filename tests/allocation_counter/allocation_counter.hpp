#pragma once
// Counts the heap allocations one thread makes, and the largest of them. A test binary that links this
// replaces the global operator new family and interposes malloc, calloc, realloc and the aligned allocators
// (so LCM's and glib's C allocations count too). Only the thread inside a CountAllocations scope counts;
// other threads (LCM's receive thread, the logger) are not the code under test.
// Under AddressSanitizer, which must own malloc, only operator new and its kin are counted.
#include <cstddef>
#include <cstdint>

namespace arm::test {

class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  // Allocations by this thread since construction.
  int64_t count() const;
  // The largest of them, in bytes (0 when there was none).
  size_t largest() const;

 private:
  int64_t start_;
  size_t outer_largest_;  // the enclosing scope's, given back with this one's at the end
};

}  // namespace arm::test
