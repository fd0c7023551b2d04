// glibc exports its allocator under __libc_* names; the functions here take the public names, so
// every allocation in the process (C++ operator new included, which calls malloc) passes through
// one counter before glibc serves it.
#include "AllocationCounter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<std::uint64_t> g_allocations{0};
void counted() {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
} // namespace

extern "C" {
int sorter_allocation_scopes = 0;
}

namespace sorter::testing {
std::uint64_t allocationCount() {
    return g_allocations.load(std::memory_order_relaxed);
}
} // namespace sorter::testing

extern "C" {
void* malloc(std::size_t n) {
    counted();
    return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
    counted();
    return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
    counted();
    return __libc_realloc(p, n);
}
void free(void* p) {
    __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t n) {
    counted();
    return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
    counted();
    return __libc_memalign(alignment, n);
}
void* reallocarray(void* p, std::size_t n, std::size_t size) {
    if (size && n > static_cast<std::size_t>(-1) / size) {
        errno = ENOMEM;
        return nullptr;
    }
    counted();
    return __libc_realloc(p, n * size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
    counted();
    void* p = __libc_memalign(alignment, n);
    if (!p && n)
        return ENOMEM;
    *out = p;
    return 0;
}
}
