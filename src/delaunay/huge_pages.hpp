#pragma once
/// \file
/// Transparent-huge-page advice for the kernel's large arrays.
///
/// The kernel's arrays span hundreds of MiB and are written once, soon after allocation. With
/// 4 KiB pages every first touch is a page fault (and a TLB miss later); on virtualised hosts a
/// fault costs tens of microseconds, several milliseconds per MiB touched, more than the kernel
/// spends computing on that memory. Advising 2 MiB pages before the first touch turns 512 faults
/// into one. The advice is a hint, ignored where unsupported.

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace delmesh::detail {

/// Ask for transparent huge pages on the whole 2 MiB pages inside [p, p + bytes).
inline void advise_huge_pages([[maybe_unused]] void* p, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  const std::uintptr_t lo = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t hi = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#endif
}

/// Reserve room for n elements in an empty vector and advise huge pages on it before anything
/// is written, so that a following resize / assign / push_back touches huge pages.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(T));
}

}  // namespace delmesh::detail
