// Two ways to count, one counter. In a plain build glibc exports its allocator under __libc_*
// names and the functions here take the public names, so every allocation in the process (C++
// operator new included, which calls malloc) passes through the counter before glibc serves it.
// Under AddressSanitizer the sanitizer owns malloc and interposing it would break its allocator
// (the interposed calls crash at start); it offers a hook on every allocation instead.
#include "AllocationCounter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define SORTER_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SORTER_UNDER_ASAN 1
#endif
#endif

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

#ifdef SORTER_UNDER_ASAN
#include <sanitizer/allocator_interface.h>

namespace {
void onMalloc(const volatile void*, std::size_t) {
    counted();
}
void onFree(const volatile void*) {}
// Installed before main(), as the interposed functions are in effect from the start.
const int g_hooks = __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree);
} // namespace

#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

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
#endif
