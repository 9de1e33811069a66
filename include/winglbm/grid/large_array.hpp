// Memory for large arrays (fields, the buffers of field files): left as the allocation has it
// (no pass over memory to zero it: its user writes it in full before reading it), aligned to
// 64 bytes, and a large one on 2 MiB pages where the kernel has transparent huge pages (also
// in its "madvise" mode): its first touch then faults 512 times less often (a page fault
// costs ~10 us on this project's virtual machines: 4 KiB pages made the allocation of a
// field file's buffers 0.3 s per rank on the paper grid), and a sweep over many streams
// needs fewer TLB entries. WINGLBM_HUGE_PAGES=0 turns the huge pages off.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>

namespace winglbm {

struct FreeLarge {
  void operator()(void* p) const { std::free(p); }
};

template <class T>
using LargeArray = std::unique_ptr<T[], FreeLarge>;

inline bool huge_pages_wanted() {
  static const bool wanted = [] {
    const char* v = std::getenv("WINGLBM_HUGE_PAGES");
    return !(v && v[0] == '0');
  }();
  return wanted;
}

// `count` values of T, uninitialised (T trivial), aligned to at least `alignment` bytes (a
// power of two up to 2 MiB; io/direct_write.hpp asks for a disk block).
template <class T>
LargeArray<T> allocate_large(std::size_t count, std::size_t alignment = 64) {
  constexpr std::size_t huge_page = std::size_t(2) << 20;
  const std::size_t bytes = count * sizeof(T);
  const std::size_t align = bytes >= 2 * huge_page && huge_pages_wanted() ? huge_page : alignment;
  const std::size_t size = (bytes + align - 1) / align * align;
  LargeArray<T> data(static_cast<T*>(std::aligned_alloc(align, size > 0 ? size : align)));
  if (!data) throw std::bad_alloc();
  if (align == huge_page) madvise(data.get(), size, MADV_HUGEPAGE);  // a hint: no error
  return data;
}

}  // namespace winglbm
