#pragma once
// Replaces the global operator new to count allocations while g_count_allocs is set (for the
// no-allocation tests). Include in exactly one source file of a test executable.
#include <atomic>
#include <cstdlib>
#include <new>

inline std::atomic<bool> g_count_allocs{false};
inline std::atomic<long> g_allocs{0};
void* operator new(std::size_t n) {
  if (g_count_allocs.load(std::memory_order_relaxed)) g_allocs.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
