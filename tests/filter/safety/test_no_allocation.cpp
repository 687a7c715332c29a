// The filter step allocates nothing after construction. This executable compiles its own copy of
// every library source with EIGEN_RUNTIME_NO_MALLOC (an Eigen heap allocation while forbidden
// fails an eigen_assert, i.e. aborts) and replaces operator new to count every other allocation
// (std::vector, std::string, ...). Checked over certified, corrected, relaxed and safe-stop steps.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "command_script.h"
#include "filter_test_scene.h"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

#include "support/counting_new.h"

using semsafe::test::g_allocations;
using semsafe::test::g_counting;

namespace semsafe::filter {
namespace {

using namespace testing;

struct NoAllocation {
  NoAllocation() {
    g_allocations = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAllocation() {
    Eigen::internal::set_is_malloc_allowed(true);
    g_counting = false;
  }
};

TEST(SafetyFilterNoAllocation, CertifyAllocatesNothingAlongAnAdversarialTrajectory) {
  const FilterSettings s;
  SafetyFilter filter(s, laptop_books_scene(s));
  filter.capture_desired_rotation(start_q());
  DiffIk ik;
  CommandScript script(3);
  FilterResult result = filter.make_result();
  Vector7d q = start_q();
  long allocations = 0;
  int corrected = 0;
  for (int k = 0; k < 1500; ++k) {
    const Vector7d u_cmd = script.next(q, ik);
    {
      NoAllocation guard;
      filter.certify(q, u_cmd, result);
      allocations += g_allocations;
    }
    corrected += result.sampling_corrections > 0;
    q += result.u_cert * s.dt_s;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(corrected, 0);   // the correction path was exercised too
}

TEST(SafetyFilterNoAllocation, RelaxedAndSafeStopStepsAllocateNothing) {
  FilterSettings s;
  s.alpha_sem.gamma = 1e5;
  SafetyFilter filter(s, laptop_books_scene(s));
  FilterResult result = filter.make_result();
  Vector7d inside = start_q();
  inside[0] = -0.35;   // TCP over the keyboard: relaxed
  Vector7d bad = start_q();
  bad[1] = NAN;
  filter.certify(start_q(), Vector7d::Zero(), result);   // first call sizes nothing new, but warm up anyway
  {
    NoAllocation guard;
    filter.certify(inside, Vector7d::Zero(), result);
    EXPECT_EQ(result.status, FilterStatus::kRelaxed);
    filter.certify(bad, Vector7d::Zero(), result);
    EXPECT_EQ(result.status, FilterStatus::kSafeStop);
    EXPECT_EQ(g_allocations, 0);
  }
}

TEST(SafetyFilterNoAllocationDeathTest, AnEigenHeapAllocationUnderTheGuardAborts) {
  EXPECT_DEATH(
      {
        NoAllocation guard;
        Eigen::VectorXd v(100);
        v.setZero();
      },
      "");
}

TEST(SafetyFilterNoAllocation, TheCountingHookSeesAllocations) {
  NoAllocation guard;
  std::vector<int>* v = new std::vector<int>(3);   // counted: operator new is replaced
  EXPECT_GE(g_allocations, 1);
  delete v;
}

}  // namespace
}  // namespace semsafe::filter
