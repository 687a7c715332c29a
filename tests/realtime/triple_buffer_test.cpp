// The lock-free "latest value" handoff between the filter thread and the 1 kHz loop: the reader
// sees whole values only (never a mix of two writes), never goes back in time, and gets the newest.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>

#include "robot/realtime/triple_buffer.h"

namespace semsafe::robot::realtime {
namespace {

struct Wide {
  std::array<std::uint64_t, 24> words{};  // large enough that a torn copy would show
};

Wide filled(std::uint64_t k) {
  Wide w;
  w.words.fill(k);
  return w;
}

TEST(TripleBuffer, ReadBeforeAnyWriteGivesTheInitialValue) {
  TripleBuffer<int> b(7);
  EXPECT_FALSE(b.has_new());
  EXPECT_EQ(b.read(), 7);
}

TEST(TripleBuffer, ReaderGetsTheNewestOfSeveralWrites) {
  TripleBuffer<int> b(0);
  b.write(1);
  b.write(2);
  b.write(3);
  EXPECT_TRUE(b.has_new());
  EXPECT_EQ(b.read(), 3);
  EXPECT_FALSE(b.has_new());
  EXPECT_EQ(b.read(), 3);  // nothing new: the same value again
}

TEST(TripleBuffer, ThreadedReaderSeesOnlyWholeValuesInNonDecreasingOrder) {
  TripleBuffer<Wide> b(filled(0));
  constexpr std::uint64_t kWrites = 300000;
  std::atomic<bool> started{false};
  bool torn = false, backwards = false;
  std::uint64_t last = 0, distinct = 0;
  std::thread reader([&] {
    started.store(true, std::memory_order_release);
    while (last != kWrites) {  // until the newest value arrives: it must
      const Wide& w = b.read();
      for (auto x : w.words) torn = torn || x != w.words[0];
      backwards = backwards || w.words[0] < last;
      if (w.words[0] != last) ++distinct;
      else std::this_thread::yield();  // the two threads may share one core
      last = w.words[0];
    }
  });
  while (!started.load(std::memory_order_acquire)) std::this_thread::yield();
  for (std::uint64_t k = 1; k <= kWrites; ++k) b.write(filled(k));
  reader.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(last, kWrites);  // the final value is the newest
  EXPECT_GT(distinct, 0u);
}

}  // namespace
}  // namespace semsafe::robot::realtime
