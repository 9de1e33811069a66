#include "winglbm/io/direct_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

namespace winglbm {

namespace {

// pwrite until everything is written; 0 or the errno.
int write_all(int fd, const char* data, std::size_t bytes, std::uint64_t offset) {
  while (bytes > 0) {
    const ssize_t n = ::pwrite(fd, data, bytes, off_t(offset));
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    data += n;
    bytes -= std::size_t(n);
    offset += std::uint64_t(n);
  }
  return 0;
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

bool direct_io_wanted() {
  static const bool wanted = [] {
    const char* v = std::getenv("WINGLBM_DIRECT_IO");
    return !(v && v[0] == '0');
  }();
  return wanted;
}

DirectBuffer::DirectBuffer(std::size_t capacity)
    : storage_(allocate_large<char>(capacity + kDirectAlignment, kDirectAlignment)),
      capacity_(capacity) {}

int write_range(const std::string& path, const char* data, std::size_t bytes, std::uint64_t offset,
                bool* direct) {
  if (direct) *direct = false;
  if (bytes == 0) return 0;
  const Fd buffered(::open(path.c_str(), O_WRONLY));
  if (buffered.get() < 0) return errno;
  // The aligned middle [lo, hi) of [offset, offset + bytes).
  const std::uint64_t a = kDirectAlignment;
  const std::uint64_t lo = (offset + a - 1) / a * a, hi = (offset + bytes) / a * a;
  if (!direct_io_wanted() || hi <= lo ||
      reinterpret_cast<std::uintptr_t>(data + (lo - offset)) % a != 0)
    return write_all(buffered.get(), data, bytes, offset);
  if (const int e = write_all(buffered.get(), data, std::size_t(lo - offset), offset)) return e;
  if (const int e =
          write_all(buffered.get(), data + (hi - offset), std::size_t(offset + bytes - hi), hi))
    return e;
  const char* middle = data + (lo - offset);
  const Fd unbuffered(::open(path.c_str(), O_WRONLY | O_DIRECT));
  if (unbuffered.get() >= 0) {
    const int e = write_all(unbuffered.get(), middle, std::size_t(hi - lo), lo);
    if (e == 0) {
      if (direct) *direct = true;
      return 0;
    }
    if (e != EINVAL) return e;  // EINVAL: the file system's alignment or no O_DIRECT at all
  }
  return write_all(buffered.get(), middle, std::size_t(hi - lo), lo);
}

}  // namespace winglbm
