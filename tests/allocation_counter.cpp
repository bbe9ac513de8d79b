// The counting global operator new behind allocation_counter.hpp (one definition for all tests).
#include "allocation_counter.hpp"

std::atomic<long> g_allocations{0};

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
