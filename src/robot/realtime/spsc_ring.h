// Bounded lock-free single-producer single-consumer ring buffer: the 1 kHz loop pushes log events,
// a writer thread pops and does the I/O. Overflow policy: the new item is dropped and counted
// (never blocks the producer, never overwrites an item the consumer has not read).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace semsafe::robot::realtime {

template <typename T, std::size_t Capacity>
class SpscRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<T>, "items are copied on the real-time path");

 public:
  SpscRing() = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer: false (and the drop counted) when full. Wait-free, no allocation.
  bool try_push(const T& item) {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ >= Capacity) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    items_[head & (Capacity - 1)] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer: false when empty.
  bool try_pop(T& out) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = items_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  static constexpr std::size_t capacity() { return Capacity; }
  // Items refused because the ring was full, since construction.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  // Items pushed and accepted, since construction.
  std::uint64_t pushed() const { return head_.load(std::memory_order_acquire); }

 private:
  std::array<T, Capacity> items_{};
  alignas(64) std::atomic<std::uint64_t> head_{0};  // next slot the producer writes
  std::uint64_t tail_cache_ = 0;                    // producer's last view of tail_
  alignas(64) std::atomic<std::uint64_t> tail_{0};  // next slot the consumer reads
  std::uint64_t head_cache_ = 0;                    // consumer's last view of head_
  alignas(64) std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace semsafe::robot::realtime
