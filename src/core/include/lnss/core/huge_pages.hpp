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
#include <type_traits>
#include <utility>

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

/*! HugePageAllocator for a buffer its owner fills right after growing it: vector::resize(n)
 *  leaves the new elements unwritten instead of value-initialising them. The first write (the
 *  first touch of each page, and the kernel's clearing of it) then happens in the threads that
 *  fill the buffer, not in a serial memset pass before them (61-day schedule rows: 134 MB).
 *  Only for implicit-lifetime element types (trivially copyable and destructible aggregates),
 *  whose objects the allocation itself creates; every element must be written before it is
 *  read. Copies and moves construct as usual. */
template <class T>
struct HugePageBufferAllocator : HugePageAllocator<T> {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "unwritten elements only of implicit-lifetime types");
  template <class U>
  struct rebind {
    using other = HugePageBufferAllocator<U>;
  };
  HugePageBufferAllocator() = default;
  template <class U>
  HugePageBufferAllocator(const HugePageBufferAllocator<U>&) noexcept {}
  template <class U>
  void construct(U*) noexcept {}  // resize(n): left for the owner to write
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};

}  // namespace lnss
