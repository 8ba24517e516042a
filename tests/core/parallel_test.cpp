// The parallel loop: every item once, and an exception thrown by an item reaches the caller
// (the lowest item's, whatever the scheduling), after every worker is done.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/parallel.h"

TEST(ParallelFor, EveryItemOnce) {
  std::vector<int> hits(1000, 0);
  mhx::parallel_for(hits.size(), 4, [&](std::size_t, std::size_t i) { ++hits[i]; });
  for (int h : hits) EXPECT_EQ(h, 1);
}

TEST(ParallelFor, AnItemsExceptionReachesTheCaller) {
  for (std::size_t workers : {1, 2, 3, 8}) {
    std::atomic<int> done{0};
    try {
      mhx::parallel_for(
          200, workers,
          [&](std::size_t, std::size_t i) {
            if (i == 37 || i == 150) throw std::runtime_error("item " + std::to_string(i));
            ++done;
          },
          2);
      ADD_FAILURE() << "no exception with " << workers << " workers";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "item 37") << workers << " workers";
    }
    EXPECT_GE(done.load(), 37) << "the items before the failing one ran";
  }
}
