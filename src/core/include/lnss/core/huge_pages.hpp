// lnss/core/huge_pages.hpp — large buffers on transparent huge pages.
//
// Why: on the 2-core VM of docs/performance.md a page fault costs several microseconds, so
// first touching a 130 MB table of schedule rows in 4 KiB pages (33 000 faults) took longer than
// computing the rows. A buffer of 2 MiB or more is allocated 2 MiB-aligned and advised as huge
// pages (madvise MADV_HUGEPAGE: advice only, ignored where THP is off): 64 faults per 128 MiB.
//
//   void* p = lnss::allocateHuge(bytes);  ...  lnss::freeHuge(p);
//   std::vector<Row, lnss::HugePageAllocator<Row>> rows;   // small vectors use operator new
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <sys/mman.h>

namespace lnss {

inline constexpr std::size_t kHugePage_bytes = std::size_t{1} << 21;

//! At least max(bytes, 2 MiB), 2 MiB-aligned, advised as huge pages; free with freeHuge.
inline void* allocateHuge(std::size_t bytes) {
  const std::size_t n = bytes < kHugePage_bytes ? kHugePage_bytes : (bytes + kHugePage_bytes - 1) / kHugePage_bytes * kHugePage_bytes;
  void* p = std::aligned_alloc(kHugePage_bytes, n);
  if (!p) throw std::bad_alloc();
  madvise(p, n, MADV_HUGEPAGE);
  return p;
}
inline void freeHuge(void* p) { std::free(p); }

//! A std allocator that puts allocations of >= 2 MiB on huge pages (allocateHuge).
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  static bool huge(std::size_t n) { return n * sizeof(T) >= kHugePage_bytes; }
  T* allocate(std::size_t n) {
    if (huge(n)) return static_cast<T*>(allocateHuge(n * sizeof(T)));
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{alignof(T)}));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (huge(n)) freeHuge(p);
    else ::operator delete(p, std::align_val_t{alignof(T)});
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

}  // namespace lnss
