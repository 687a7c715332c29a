// Replaces the global operator new/delete with versions that count allocations while
// g_counting is set, for the tests that prove a hot path allocates nothing. Include it in exactly
// one source file of a test executable (it defines the replacement operators).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace semsafe::test {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};

inline void* counted_alloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace semsafe::test

void* operator new(std::size_t size) { return semsafe::test::counted_alloc(size); }
void* operator new[](std::size_t size) { return semsafe::test::counted_alloc(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return std::malloc(size == 0 ? 1 : size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return std::malloc(size == 0 ? 1 : size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
