#include "fbm/core/internal/parallel.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace fbm::internal {

void* AllocateLarge(std::size_t bytes) {
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (p == nullptr) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  ::madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a kernel without huge pages ignores it
#endif
  return p;
}

void FreeLarge(void* p) noexcept { std::free(p); }

void* HugePageResource::do_allocate(std::size_t bytes, std::size_t alignment) {
  if (bytes >= kHugePageFrom && alignment <= kHugePage) return AllocateLarge(bytes);
  return ::operator new(bytes, std::align_val_t{alignment});
}

void HugePageResource::do_deallocate(void* p, std::size_t bytes, std::size_t alignment) {
  if (bytes >= kHugePageFrom && alignment <= kHugePage) return FreeLarge(p);
  ::operator delete(p, std::align_val_t{alignment});
}

}  // namespace fbm::internal
