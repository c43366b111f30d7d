#pragma once
// Minimal parallel loop and a default-initialising allocator, for the few places where large
// buffers are filled: on virtual machines the first touch of fresh memory dominates, and two
// threads touch it nearly twice as fast.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <memory>
#include <memory_resource>
#include <thread>
#include <vector>

namespace fbm::internal {

// The hardware threads, at least 1.
inline int HardwareThreads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

// Calls fn(0) on the calling thread and fn(1) ... fn(threads - 1) on threads of their own, and
// returns when all are done. An exception thrown by any call (std::bad_alloc, an fbm::Error) is
// rethrown here after every thread has been joined (the first one thrown is kept): an exception
// that escaped a thread, or left one unjoined, would end the program with an abort.
template <typename Fn>
void RunOnThreads(int threads, Fn fn) {
  std::vector<std::exception_ptr> failures(static_cast<std::size_t>(std::max(1, threads)));
  auto guarded = [&](int t) {
    try {
      fn(t);
    } catch (...) {
      failures[static_cast<std::size_t>(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(guarded, t);
    } catch (...) {  // no thread could be started: run the part here
      guarded(t);
    }
  }
  guarded(0);
  for (auto& th : pool) th.join();
  for (const auto& f : failures) {
    if (f) std::rethrow_exception(f);
  }
}

// Calls fn(begin, end) on disjoint parts of [0, n), on up to `max_threads` threads (0: all
// hardware threads), serially when n is below `min_per_thread` per thread.
template <typename Fn>
void ParallelFor(std::size_t n, Fn fn, std::size_t min_per_thread = 1, unsigned max_threads = 0) {
  unsigned threads = max_threads > 0 ? max_threads : static_cast<unsigned>(HardwareThreads());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_per_thread))));
  if (threads <= 1) {
    fn(std::size_t{0}, n);
    return;
  }
  const std::size_t chunk = (n + threads - 1) / threads;
  RunOnThreads(static_cast<int>(threads), [&](int t) {
    const std::size_t b = std::min(n, static_cast<std::size_t>(t) * chunk), e = std::min(n, b + chunk);
    fn(b, e);
  });
}

// Calls fn(job, worker) for every job in [0, n), handed out one at a time to up to `max_threads`
// threads (0: all hardware threads), for jobs of unequal cost; serially (worker 0) for one thread
// or one job. `worker` is the calling thread's index, below the thread count, for state a thread
// keeps from job to job. Exceptions as RunOnThreads.
template <typename Fn>
void ParallelForEachJobOnWorkers(std::size_t n, Fn fn, unsigned max_threads = 0) {
  const std::size_t wanted = max_threads > 0 ? max_threads : static_cast<unsigned>(HardwareThreads());
  const int threads = static_cast<int>(std::min(wanted, n));
  if (threads <= 1) {
    for (std::size_t job = 0; job < n; ++job) fn(job, 0);
    return;
  }
  std::atomic<std::size_t> next{0};
  RunOnThreads(threads, [&](int worker) {
    for (std::size_t job; (job = next.fetch_add(1)) < n;) fn(job, worker);
  });
}

// The same for fn(job).
template <typename Fn>
void ParallelForEachJob(std::size_t n, Fn fn, unsigned max_threads = 0) {
  ParallelForEachJobOnWorkers(n, [&](std::size_t job, int) { fn(job); }, max_threads);
}

// Buffers of at least kHugePageFrom bytes are placed on 2 MiB boundaries and offered to the
// kernel's transparent huge pages (madvise): a capture's 1.3 GB then costs some 650 page faults
// instead of 330 000, which on a virtual machine are most of the time its first touch takes.
// Where the kernel has no such pages (or they are off) the advice is ignored. From 4 MiB on (32
// until the thirteenth session of issue 11): rounding to whole huge pages then adds at most half
// a buffer's size, and the dense human's 120 x 4 000 (a 5.8 MB capture) took 0.15-0.16 s instead of
// 0.17 s (2 529 page faults instead of 5 505), peak 33 MB instead of 26 (whole huge pages of the
// tails' reserves are resident); the 1 000 x 100 000 chain's peak stayed 2.07 GB.
inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
inline constexpr std::size_t kHugePageFrom = std::size_t{4} << 20;
void* AllocateLarge(std::size_t bytes);  // aligned to kHugePage, huge pages advised; throws std::bad_alloc
void FreeLarge(void* p) noexcept;

// An allocator's construct() that leaves trivially constructible elements uninitialised on
// resize, so a buffer can be filled once (in parallel) instead of zeroed first.
template <typename Allocator>
struct DefaultInitConstruct : Allocator {
  using Allocator::Allocator;
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// std::allocator, default-initialising; large buffers as above.
template <typename T>
struct DefaultInitAllocator : DefaultInitConstruct<std::allocator<T>> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  T* allocate(std::size_t n) {
    if (n >= kHugePageFrom / sizeof(T)) return static_cast<T*>(AllocateLarge(n * sizeof(T)));
    return std::allocator<T>::allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n >= kHugePageFrom / sizeof(T)) return FreeLarge(p);
    std::allocator<T>::deallocate(p, n);
  }
};

// The same for std::pmr containers: default-initialising, from a given memory resource (the
// default resource when none is given, and for copies).
template <typename T>
struct DefaultInitPmrAllocator : DefaultInitConstruct<std::pmr::polymorphic_allocator<T>> {
  template <typename U>
  struct rebind {
    using other = DefaultInitPmrAllocator<U>;
  };
  DefaultInitPmrAllocator() noexcept = default;
  DefaultInitPmrAllocator(std::pmr::memory_resource* resource) noexcept  // NOLINT: implicit, as the base's
      : DefaultInitConstruct<std::pmr::polymorphic_allocator<T>>(resource) {}
  template <typename U>
  DefaultInitPmrAllocator(const DefaultInitPmrAllocator<U>& other) noexcept  // NOLINT: as the base's
      : DefaultInitConstruct<std::pmr::polymorphic_allocator<T>>(other.resource()) {}
  DefaultInitPmrAllocator select_on_container_copy_construction() const { return {}; }
};

// A memory resource for std::pmr::monotonic_buffer_resource's blocks: from kHugePageFrom bytes on
// by AllocateLarge (huge pages advised), smaller ones by operator new. Many small buffers used in
// turn (the pairwise pass's 4 000 tails of a tile pair, 100 MB at 100 000 frames) then sit on a
// few dozen huge pages instead of 25 000 small ones, each of whose appends missed the TLB.
class HugePageResource : public std::pmr::memory_resource {
 private:
  void* do_allocate(std::size_t bytes, std::size_t alignment) override;
  void do_deallocate(void* p, std::size_t bytes, std::size_t alignment) override;
  bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override { return this == &other; }
};

}  // namespace fbm::internal
