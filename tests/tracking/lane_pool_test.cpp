#include "tracking/lane_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <string>
#include <stdexcept>
#include <thread>
#include <vector>

namespace dvm::tracking {
namespace {

// Every lane runs once a round, round after round, the lanes shared out over the threads.
TEST(LanePool, RunsEveryLaneOnceARoundOnTheThreadsAskedFor) {
  LanePool pool(3);
  std::vector<int> runs(7, 0);
  std::vector<std::thread::id> ran_on(7);
  for (int round = 0; round < 50; ++round) {
    pool.Run(7, [&](int k) {
      ++runs[static_cast<size_t>(k)];
      ran_on[static_cast<size_t>(k)] = std::this_thread::get_id();
    });
  }
  for (int n : runs) EXPECT_EQ(n, 50);
  EXPECT_EQ(std::set<std::thread::id>(ran_on.begin(), ran_on.end()).size(), 3u);
  EXPECT_EQ(ran_on[0], std::this_thread::get_id());  // the caller takes its share
}

// A lane's exception reaches the caller (the first lane's of several), and the pool goes on.
TEST(LanePool, RethrowsTheFirstFailingLanesExceptionAndGoesOn) {
  LanePool pool(2);
  try {
    pool.Run(4, [](int k) {
      if (k >= 1) throw std::runtime_error("lane " + std::to_string(k));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "lane 1");
  }
  std::atomic<int> done{0};
  pool.Run(4, [&](int) { ++done; });
  EXPECT_EQ(done.load(), 4);
}

}  // namespace
}  // namespace dvm::tracking
