#pragma once
/// @file
/// An allocator for large scratch buffers that are read at random (internal, not installed).

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace artisan::modeling::detail {

/// std::allocator, except that a block of 256 KiB or more is aligned to 2 MiB and asks the
/// kernel for transparent huge pages (Linux, where THP is "madvise"). A buffer of megabytes read
/// at random (the planar merge's region records) otherwise misses the TLB on nearly every
/// access: on a virtual machine each miss is a two-level page walk. Elsewhere, or when the
/// kernel declines, the block is plain memory.
template <typename T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t{2} << 20;
  static constexpr std::size_t kMinBytes = std::size_t{256} << 10;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>& /*other*/) {
  }  // NOLINT(google-explicit-constructor)

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= kMinBytes) {
      const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
      if (void* p = std::aligned_alloc(kHuge, rounded); p != nullptr) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a refusal leaves plain pages
#endif
        return static_cast<T*>(p);
      }
      throw std::bad_alloc();
    }
    return static_cast<T*>(::operator new (bytes, std::align_val_t{alignof(T)}));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) >= kMinBytes) {
      std::free(p);
    } else {
      ::operator delete (p, std::align_val_t{alignof(T)});
    }
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U>& /*other*/) const {
    return true;
  }
  template <typename U>
  bool operator!=(const HugePageAllocator<U>& /*other*/) const {
    return false;
  }
};

}  // namespace artisan::modeling::detail
