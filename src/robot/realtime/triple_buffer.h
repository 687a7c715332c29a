// Lock-free "latest value" handoff between one writer thread and one reader thread (the filter
// thread and the 1 kHz loop, in either direction): the writer never waits, the reader always gets
// the newest complete value, and neither allocates.
#pragma once

#include <atomic>
#include <cstdint>
#include <type_traits>

namespace semsafe::robot::realtime {

// Three slots: one owned by the writer, one by the reader, one in the middle that they swap with
// through a single atomic byte. The dirty bit says the middle slot holds a value the reader has
// not taken yet. Exactly one writer thread and one reader thread.
template <typename T>
class TripleBuffer {
  static_assert(std::is_trivially_copyable_v<T>, "slots are copied on the real-time path");

 public:
  explicit TripleBuffer(const T& initial = T{}) {
    for (auto& s : slots_) s = initial;
  }
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // Writer side: publish a complete value. Wait-free.
  void write(const T& value) {
    slots_[back_] = value;
    back_ = middle_.exchange(static_cast<std::uint8_t>(back_ | kDirty), std::memory_order_acq_rel) & kIndex;
  }

  // Reader side: the newest published value (the previous one again if nothing new). Wait-free.
  const T& read() {
    if (middle_.load(std::memory_order_relaxed) & kDirty)
      front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return slots_[front_];
  }

  // Reader side: true when a value newer than the last read() is waiting.
  bool has_new() const { return (middle_.load(std::memory_order_acquire) & kDirty) != 0; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kDirty = 0x4;

  T slots_[3];
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t back_ = 0;   // writer's slot
  alignas(64) std::uint8_t front_ = 2;  // reader's slot
};

}  // namespace semsafe::robot::realtime
