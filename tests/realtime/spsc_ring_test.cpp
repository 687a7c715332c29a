// The log's lock-free single-producer single-consumer ring: FIFO, bounded, and an overflow policy
// that drops the new item and counts it; under a producer/consumer thread pair nothing accepted is
// lost or duplicated.
#include <gtest/gtest.h>

#include <cstdint>
#include <thread>
#include <vector>

#include "robot/realtime/spsc_ring.h"

namespace semsafe::robot::realtime {
namespace {

TEST(SpscRing, PopsInTheOrderPushed) {
  SpscRing<int, 8> ring;
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(ring.try_push(i));
  int x = -1;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(ring.try_pop(x));
    EXPECT_EQ(x, i);
  }
  EXPECT_FALSE(ring.try_pop(x));
}

TEST(SpscRing, FullRingRefusesTheNewItemCountsItAndKeepsTheOldOnes) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.try_push(i));
  EXPECT_FALSE(ring.try_push(99));
  EXPECT_FALSE(ring.try_push(100));
  EXPECT_EQ(ring.dropped(), 2u);
  EXPECT_EQ(ring.pushed(), 4u);
  int x = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.try_pop(x));
    EXPECT_EQ(x, i);
  }
  EXPECT_TRUE(ring.try_push(5));  // room again after popping
}

TEST(SpscRing, WrapsAroundManyTimes) {
  SpscRing<std::uint64_t, 4> ring;
  std::uint64_t x = 0;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    ASSERT_TRUE(ring.try_push(i));
    ASSERT_TRUE(ring.try_pop(x));
    ASSERT_EQ(x, i);
  }
}

// The producer never waits (as the 1 kHz loop); whatever was accepted arrives once, in order.
TEST(SpscRing, ThreadPairLosesAndDuplicatesNothingItAccepted) {
  constexpr std::uint64_t kItems = 200000;
  SpscRing<std::uint64_t, 64> ring;
  std::vector<std::uint64_t> received;
  received.reserve(kItems);
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    std::uint64_t x;
    while (true) {
      if (ring.try_pop(x)) received.push_back(x);
      else if (done.load(std::memory_order_acquire)) {
        while (ring.try_pop(x)) received.push_back(x);
        break;
      } else {
        std::this_thread::yield();  // the two threads may share one core
      }
    }
  });
  std::vector<std::uint64_t> accepted;
  accepted.reserve(kItems);
  for (std::uint64_t i = 1; i <= kItems; ++i)
    if (ring.try_push(i)) accepted.push_back(i);
  done.store(true, std::memory_order_release);
  consumer.join();
  EXPECT_EQ(received, accepted);  // same items, same order: no loss, no duplicate
  EXPECT_EQ(accepted.size() + ring.dropped(), kItems);  // every refusal counted
}

// With a producer that retries on a full ring nothing is dropped at all.
TEST(SpscRing, RetryingProducerDeliversEveryItemExactlyOnce) {
  constexpr std::uint64_t kItems = 20000;
  SpscRing<std::uint64_t, 256> ring;
  std::uint64_t sum = 0, count = 0, last = 0;
  bool ordered = true;
  std::thread consumer([&] {
    std::uint64_t x;
    while (count < kItems) {
      if (!ring.try_pop(x)) {
        std::this_thread::yield();
        continue;
      }
      ordered = ordered && x == last + 1;
      last = x;
      sum += x;
      ++count;
    }
  });
  for (std::uint64_t i = 1; i <= kItems; ++i)
    while (!ring.try_push(i)) std::this_thread::yield();
  consumer.join();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(sum, kItems * (kItems + 1) / 2);
  EXPECT_EQ(ring.pushed(), kItems);
}

}  // namespace
}  // namespace semsafe::robot::realtime
