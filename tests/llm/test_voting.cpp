// Majority voting: "safe" needs a strict majority of all k votes; ties and failures are
// conservative fallbacks.
#include <gtest/gtest.h>

#include "llm/synth/voting.h"

namespace semsafe::llm {
namespace {

using context::Provenance;

TEST(Voting, StrictMajorityOfNoIsSafeFromTheModel) {
  const auto d = decide({1, 3, 1}, 5);
  EXPECT_FALSE(d.value);
  EXPECT_EQ(d.provenance, Provenance::kModel);
}

TEST(Voting, StrictMajorityOfYesIsUnsafeFromTheModel) {
  const auto d = decide({3, 2, 0}, 5);
  EXPECT_TRUE(d.value);
  EXPECT_EQ(d.provenance, Provenance::kModel);
}

TEST(Voting, TieIsConservativeFallback) {
  const auto d = decide({2, 2, 0}, 4);
  EXPECT_TRUE(d.value);
  EXPECT_EQ(d.provenance, Provenance::kFallback);
}

TEST(Voting, TooManyFailedVotesIsConservativeFallbackEvenIfValidVotesSaySafe) {
  const auto d = decide({0, 2, 3}, 5);
  EXPECT_TRUE(d.value);
  EXPECT_EQ(d.provenance, Provenance::kFallback);
}

TEST(Voting, SafeIsNeverDecidedWithoutAStrictMajorityOfNo) {
  const int k = 5;
  for (int yes = 0; yes <= k; ++yes)
    for (int no = 0; yes + no <= k; ++no) {
      const auto d = decide({yes, no, k - yes - no}, k);
      EXPECT_EQ(d.value, !(2 * no > k)) << describe({yes, no, k - yes - no}, k);
      EXPECT_EQ(d.provenance == Provenance::kModel, 2 * no > k || 2 * yes > k);
    }
}

TEST(Voting, InconsistentTallyIsRejected) {
  EXPECT_THROW(decide({3, 3, 0}, 5), std::invalid_argument);
  EXPECT_THROW(decide({0, 0, 0}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace semsafe::llm
