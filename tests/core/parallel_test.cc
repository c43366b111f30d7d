// An exception in any part of a parallel loop reaches the caller after every thread is joined,
// instead of ending the program (an exception escaping a std::thread calls std::terminate).
#include "fbm/core/internal/parallel.h"

#include <atomic>
#include <stdexcept>

#include <gtest/gtest.h>

#include "fbm/core/error.h"

namespace fbm::internal {
namespace {

TEST(Parallel, EveryPartRunsOnce) {
  std::vector<std::atomic<int>> hits(1000);
  ParallelFor(hits.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) ++hits[i];
  }, 1, 4);
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(Parallel, AnExceptionOnAWorkerThreadReachesTheCaller) {
  std::atomic<int> finished{0};
  EXPECT_THROW(RunOnThreads(4, [&](int t) {
                 if (t == 2) throw Error("part 2 failed");
                 ++finished;
               }),
               Error);
  EXPECT_EQ(finished.load(), 3);  // the other parts ran to their end
}

TEST(Parallel, AnExceptionOnTheCallingThreadWaitsForTheOthers) {
  std::atomic<int> finished{0};
  EXPECT_THROW(RunOnThreads(3, [&](int t) {
                 if (t == 0) throw std::bad_alloc();
                 ++finished;
               }),
               std::bad_alloc);
  EXPECT_EQ(finished.load(), 2);
  EXPECT_THROW(ParallelFor(100, [](std::size_t b, std::size_t) {
                 if (b > 0) throw std::runtime_error("a later chunk");
               }, 1, 2),
               std::runtime_error);
}

}  // namespace
}  // namespace fbm::internal
