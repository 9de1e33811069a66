// Writing a large contiguous range of a file past the page cache (O_DIRECT), for the
// checkpoints' populations (hdf5.cpp's write_rows).
//
// Why: a buffered write first puts every 4 KiB page of the file in the page cache, where each
// fresh page can cost more than the disk's own write (docs/design/architecture.md, "Output past
// the page cache"). A direct write moves the data from the caller's (already touched) buffer to
// the disk with no page of its own.
//
// How: O_DIRECT needs the file offset, the length and the memory address aligned to the
// device's block; the middle of the range, from the first to the last multiple of
// kDirectAlignment, is written direct, the unaligned head and tail (shared with the
// neighbouring rank's range) through the page cache. The caller's data must lie at an address
// congruent to its file offset modulo kDirectAlignment (DirectBuffer::for_offset). Where the
// file system refuses O_DIRECT (tmpfs, some network file systems: EINVAL), everything goes
// through the page cache. WINGLBM_DIRECT_IO=0 turns direct writes off.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "winglbm/grid/large_array.hpp"

namespace winglbm {

inline constexpr std::size_t kDirectAlignment = 4096;

bool direct_io_wanted();

// A reusable buffer for up to `capacity` bytes at a time: for data to be written at file
// offset `offset`, place it at for_offset(offset), congruent to the offset modulo
// kDirectAlignment. A large one lies on transparent huge pages (grid/large_array.hpp).
class DirectBuffer {
 public:
  explicit DirectBuffer(std::size_t capacity);
  char* for_offset(std::uint64_t offset) {
    return storage_.get() + std::size_t(offset % kDirectAlignment);
  }
  std::size_t capacity() const { return capacity_; }

 private:
  LargeArray<char> storage_;
  std::size_t capacity_ = 0;
};

// Writes data[0 .. bytes) at `offset` of `path` (existing, open elsewhere for the file's other
// parts). Returns 0, or the errno of the write that failed (ENOSPC, EDQUOT, ...). `direct`:
// set to whether any part went past the page cache (for the report).
int write_range(const std::string& path, const char* data, std::size_t bytes, std::uint64_t offset,
                bool* direct = nullptr);

}  // namespace winglbm
