// Counts the heap allocations of the whole process (every thread): malloc, calloc, realloc,
// posix_memalign, aligned_alloc, memalign and operator new all end in the interposed functions
// of AllocationCounter.cpp, which forward to glibc's own. Link that file into an executable to
// measure what a piece of code allocates.
#pragma once

#include <cstdint>

namespace sorter::testing {

std::uint64_t allocationCount(); // allocations since the process started
// Non-zero while an AllocationScope lives: to find what allocates, break in gdb on malloc with
// the condition sorter_allocation_scopes > 0.
extern "C" int sorter_allocation_scopes;

// Allocations made while this object lives.
class AllocationScope {
  public:
    AllocationScope() : start_(allocationCount()) { ++sorter_allocation_scopes; }
    ~AllocationScope() { --sorter_allocation_scopes; }
    AllocationScope(const AllocationScope&) = delete;
    AllocationScope& operator=(const AllocationScope&) = delete;
    std::uint64_t count() const { return allocationCount() - start_; }

  private:
    std::uint64_t start_;
};

} // namespace sorter::testing
