// An exception in any part of a parallel loop reaches the caller after every thread is joined,
// instead of ending the program (an exception escaping a std::thread calls std::terminate).
#include "fbm/core/internal/parallel.h"

#include <atomic>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <thread>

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

// Jobs handed out one at a time: each runs once, whatever the number of jobs and of threads; a
// job's exception reaches the caller.
TEST(Parallel, EveryJobRunsOnce) {
  for (std::size_t n : {0, 1, 5, 1000}) {
    for (unsigned threads : {0u, 1u, 3u}) {
      std::vector<std::atomic<int>> hits(n);
      ParallelForEachJob(n, [&](std::size_t job) { ++hits[job]; }, threads);
      for (const auto& h : hits) EXPECT_EQ(h.load(), 1) << n << " jobs, " << threads << " threads";
    }
  }
  EXPECT_THROW(ParallelForEachJob(50, [](std::size_t job) {
                 if (job == 17) throw Error("job 17 failed");
               }, 2),
               Error);
}

// With the worker's index: every job once, each worker's index below the threads asked for
// (and below the jobs), and no two threads with the same index.
TEST(Parallel, EveryJobRunsOnceOnANumberedWorker) {
  for (std::size_t n : {0, 1, 5, 1000}) {
    for (unsigned threads : {1u, 2u, 3u}) {
      std::vector<std::atomic<int>> hits(n);
      std::vector<std::atomic<std::thread::id>> owner(threads);
      std::atomic<int> bad{0};
      ParallelForEachJobOnWorkers(n, [&](std::size_t job, int worker) {
        ++hits[job];
        if (worker < 0 || static_cast<std::size_t>(worker) >= std::min<std::size_t>(threads, n)) {
          ++bad;
          return;
        }
        std::thread::id none{};
        const std::thread::id me = std::this_thread::get_id();
        if (!owner[worker].compare_exchange_strong(none, me) && none != me) ++bad;
      }, threads);
      for (const auto& h : hits) EXPECT_EQ(h.load(), 1) << n << " jobs, " << threads << " threads";
      EXPECT_EQ(bad.load(), 0) << n << " jobs, " << threads << " threads";
    }
  }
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

// Buffers from kHugePageFrom bytes on start on a huge page's boundary (what the kernel needs to
// back them with huge pages), smaller ones come from std::allocator; both hold what is written,
// through growth across the size and back (each freed by the path that made it: ASan checks).
TEST(DefaultInitAllocator, LargeBuffersStartOnHugePageBoundaries) {
  std::vector<float, DefaultInitAllocator<float>> v(1000);
  std::iota(v.begin(), v.end(), 0.0f);
  const std::size_t large = kHugePageFrom / sizeof(float) + 3;
  v.resize(large);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePage, 0u);
  for (std::size_t i = 0; i < 1000; ++i) ASSERT_EQ(v[i], static_cast<float>(i));
  v[large - 1] = 7.0f;
  EXPECT_EQ(v.back(), 7.0f);
  v.resize(10);
  v.shrink_to_fit();
  EXPECT_EQ(v[9], 9.0f);
  std::vector<std::uint8_t, DefaultInitAllocator<std::uint8_t>> bytes(kHugePageFrom - 1, 1);
  EXPECT_EQ(bytes.back(), 1);
  bytes.push_back(2);  // reallocates past the size: the large path
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(bytes.data()) % kHugePage, 0u);
  EXPECT_EQ(bytes[kHugePageFrom - 2], 1);
  EXPECT_EQ(bytes.back(), 2);
}

}  // namespace
}  // namespace fbm::internal
