// write_range (io/direct_write.hpp): the bytes land at their offset whatever the alignment of
// the range, its head and tail going through the page cache and its middle past it, and the
// rest of the file is left alone. The reference is the data itself, read back with ordinary
// reads after the write.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "winglbm/io/direct_write.hpp"

using namespace winglbm;

namespace {

std::vector<char> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string temp_file(std::size_t bytes) {
  // In the working directory (the build tree: a disk, where /tmp may be a tmpfs without
  // O_DIRECT).
  char name[] = "winglbm_direct_write_XXXXXX";
  const int fd = ::mkstemp(name);
  EXPECT_GE(fd, 0);
  const std::vector<char> zeros(bytes, 0);
  EXPECT_EQ(::write(fd, zeros.data(), bytes), ssize_t(bytes));
  ::close(fd);
  return name;
}

}  // namespace

TEST(DirectWrite, BufferIsCongruentToItsOffset) {
  DirectBuffer b(100);
  EXPECT_EQ(b.capacity(), 100u);
  for (std::uint64_t offset : {0ull, 1ull, 4095ull, 4096ull, 12345ull})
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.for_offset(offset)) % kDirectAlignment,
              offset % kDirectAlignment);
}

TEST(DirectWrite, RangesLandAtTheirOffsets) {
  const std::size_t file_bytes = 64 * kDirectAlignment;
  // Ranges: inside one block, across one boundary, aligned at both ends, unaligned at both
  // ends over many blocks, aligned start and ragged end.
  const std::vector<std::pair<std::uint64_t, std::size_t>> ranges = {
      {100, 200},
      {4000, 300},
      {8192, 4 * kDirectAlignment},
      {5000, 20 * kDirectAlignment + 77},
      {40960, 9000}};
  for (const auto& [offset, bytes] : ranges) {
    const std::string path = temp_file(file_bytes);
    DirectBuffer b(bytes);
    char* data = b.for_offset(offset);
    for (std::size_t k = 0; k < bytes; ++k) data[k] = char(1 + (k * 7 + offset) % 251);
    bool direct = false;
    EXPECT_EQ(write_range(path, data, bytes, offset, &direct), 0);
    const std::vector<char> back = read_file(path);
    ASSERT_EQ(back.size(), file_bytes);
    std::size_t wrong = 0;
    for (std::size_t k = 0; k < file_bytes; ++k) {
      const bool inside = k >= offset && k < offset + bytes;
      const char expected = inside ? data[k - offset] : 0;
      wrong += back[k] != expected;
    }
    EXPECT_EQ(wrong, 0u) << "range at " << offset << ", " << bytes << " bytes"
                         << (direct ? " (middle written direct)" : " (all buffered)");
    std::remove(path.c_str());
  }
}

TEST(DirectWrite, AMissingFileIsAnError) {
  DirectBuffer b(10);
  EXPECT_NE(write_range("/tmp/winglbm_no_such_dir/x", b.for_offset(0), 10, 0), 0);
}
