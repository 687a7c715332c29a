// The log's I/O end: every event pushed by the 1 kHz side reaches the sink as one formatted line,
// and drops on a full ring are reported, not silent.
#include <gtest/gtest.h>

#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "robot/realtime/log_writer.h"

namespace semsafe::robot::realtime {
namespace {

struct CollectingSink {
  std::mutex mutex;
  std::vector<std::string> lines;
  LogWriter::Sink sink() {
    return [this](const LogEvent&, const std::string& line) {
      std::lock_guard<std::mutex> lock(mutex);
      lines.push_back(line);
    };
  }
};

TEST(LogWriter, FormatsAStopWithItsCauseAgeAndMessage) {
  LogEvent e;
  e.kind = LogKind::kStop;
  e.cause = StopCause::kFilterException;
  e.time_s = 1.25;
  e.command_age_s = 0.012;
  e.velocity[3] = -0.75;
  std::snprintf(e.message, kMessageChars, "QP infeasible");
  EXPECT_EQ(format_log_event(e),
            "t=1.250 s stop: filter exception (QP infeasible); command age 0.012 s; max |dq_cmd| 0.750 rad/s");
}

TEST(LogWriter, DeliversEveryEventAndDrainsTheRestOnShutdown) {
  LogRing ring;
  CollectingSink out;
  {
    LogWriter writer(ring, out.sink(), 0.001);
    for (int i = 0; i < 100; ++i) {
      LogEvent e;
      e.kind = LogKind::kRearmed;
      e.time_s = i;
      e.command_age_s = -1;
      ASSERT_TRUE(ring.try_push(e));
    }
  }
  ASSERT_EQ(out.lines.size(), 100u);
  EXPECT_EQ(out.lines[0], "t=0.000 s rearmed; max |dq_cmd| 0.000 rad/s");
  EXPECT_EQ(out.lines[99].substr(0, 10), "t=99.000 s");
}

TEST(LogWriter, ReportsEventsDroppedOnAFullRing) {
  LogRing ring;
  for (std::size_t i = 0; i < LogRing::capacity() + 3; ++i) ring.try_push(LogEvent{});
  CollectingSink out;
  {
    LogWriter writer(ring, out.sink(), 0.001);
  }
  EXPECT_EQ(out.lines.size(), LogRing::capacity() + 1);
  EXPECT_NE(out.lines.back().find("3 log events dropped"), std::string::npos) << out.lines.back();
}

}  // namespace
}  // namespace semsafe::robot::realtime
