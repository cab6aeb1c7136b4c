#include "exr_stream.hpp"
#include <Iex.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include "rendeq/io/output.hpp"

namespace rendeq {

namespace {
constexpr std::size_t kBuffer = 1 << 16;
}

void write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) throw WriteError(std::strerror(k < 0 ? errno : EIO));
    p += k;
    n -= std::size_t(k);
  }
}

FdOStream::FdOStream(int fd, const std::string& name) : Imf::OStream(name.c_str()), fd_(fd) { buf_.reserve(kBuffer); }

void FdOStream::put(const char* data, std::size_t n, std::uint64_t at) {
  while (n > 0) {
    const ssize_t k = ::pwrite(fd_, data, n, off_t(at));
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      err_ = k < 0 ? errno : EIO;
      throw Iex::IoExc(std::string(fileName()) + ": " + std::strerror(err_));
    }
    data += k;
    n -= std::size_t(k);
    at += std::uint64_t(k);
  }
}

void FdOStream::flush() {
  if (buf_.empty()) return;
  put(buf_.data(), buf_.size(), buf_start_);
  buf_start_ += buf_.size();
  buf_.clear();
}

void FdOStream::write(const char c[], int n) {
  if (n <= 0) return;
  if (buf_.size() + std::size_t(n) > kBuffer) flush();
  if (std::size_t(n) >= kBuffer) {
    put(c, std::size_t(n), buf_start_);
    buf_start_ += std::uint64_t(n);
    return;
  }
  buf_.insert(buf_.end(), c, c + n);
}

std::uint64_t FdOStream::tellp() { return buf_start_ + buf_.size(); }

void FdOStream::seekp(std::uint64_t pos) {
  flush();
  buf_start_ = pos;
}

void FdOStream::finish() {
  if (err_ == 0) {
    try {
      flush();
    } catch (const std::exception&) {
    }
  }
  if (err_ != 0) throw WriteError(std::strerror(err_));
}

void write_exr_stream(const std::string& path, const std::function<void(Imf::OStream& os)>& write) {
  write_atomically_fd(path, [&](int fd) {
    FdOStream os(fd, path);
    try {
      write(os);
    } catch (const std::exception&) {
      if (os.error() != 0) throw WriteError(std::strerror(os.error()));  // the cause, not OpenEXR's wrapping
      throw;
    }
    os.finish();
  });
}

}  // namespace rendeq
