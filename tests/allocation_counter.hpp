#pragma once
// Counting global operator new, so a test can assert that a hot path allocates nothing.
// Include it in exactly one source file of a test executable (it replaces operator new).
// Off under AddressSanitizer: ASan brings its own operator new, and mixing the two trips its
// alloc-dealloc check; there the tests fall back to weaker checks, the Release run does this one.
#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define PARKBENCH_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PARKBENCH_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef PARKBENCH_COUNT_ALLOCATIONS
#define PARKBENCH_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<long> g_allocations {0};
}  // namespace

#if PARKBENCH_COUNT_ALLOCATIONS
#if defined(__GNUC__) && !defined(__clang__)
// GCC flags free() on operator-new memory once inlined, though the pair here is consistent.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif
