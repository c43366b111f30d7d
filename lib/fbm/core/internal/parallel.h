#pragma once
// Minimal parallel loop and a default-initialising allocator, for the few places where large
// buffers are filled: on virtual machines the first touch of fresh memory dominates, and two
// threads touch it nearly twice as fast.

#include <algorithm>
#include <cstddef>
#include <memory>
#include <thread>
#include <vector>

namespace fbm::internal {

// Calls fn(begin, end) on disjoint parts of [0, n), on up to `max_threads` threads (0: all
// hardware threads), serially when n is below `min_per_thread` per thread.
template <typename Fn>
void ParallelFor(std::size_t n, Fn fn, std::size_t min_per_thread = 1, unsigned max_threads = 0) {
  unsigned threads = max_threads > 0 ? max_threads : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_per_thread))));
  if (threads <= 1) {
    fn(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> pool;
  const std::size_t chunk = (n + threads - 1) / threads;
  for (unsigned t = 1; t < threads; ++t) {
    const std::size_t b = std::min(n, t * chunk), e = std::min(n, b + chunk);
    pool.emplace_back([=, &fn] { fn(b, e); });
  }
  fn(std::size_t{0}, std::min(n, chunk));
  for (auto& th : pool) th.join();
}

// std::allocator that leaves trivially constructible elements uninitialised on resize, so a
// buffer can be filled once (in parallel) instead of zeroed first.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  using std::allocator<T>::allocator;
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

}  // namespace fbm::internal
