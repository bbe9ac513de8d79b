#pragma once
// Counting global operator new, so a test can assert that a hot path allocates nothing.
// The counting operator new lives in allocation_counter.cpp, linked into every test executable.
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

//! Global operator-new calls so far (0 forever where counting is off).
extern std::atomic<long> g_allocations;
