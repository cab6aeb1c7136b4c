#pragma once
// OpenEXR and raw bytes through the file descriptor of write_atomically_fd's exclusive temporary file
// (never reopened by name). Private to src/io/.
#include <ImfIO.h>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rendeq {

// Writes all n bytes at the current offset (retrying short writes and EINTR); throws WriteError with
// strerror (e.g. "No space left on device", "File too large").
void write_all(int fd, const void* data, std::size_t n);

// A buffered Imf::OStream over a descriptor. Errors are thrown as Iex::IoExc (what OpenEXR's own
// streams throw, so every OpenEXR catch site treats them alike) and remembered: OpenEXR swallows
// errors in ~OutputFile (its line offset table is written there), finish() reports them.
class FdOStream : public Imf::OStream {
 public:
  FdOStream(int fd, const std::string& name);
  void write(const char c[], int n) override;
  std::uint64_t tellp() override;
  void seekp(std::uint64_t pos) override;
  // Writes what is buffered; throws WriteError if any write failed (also one OpenEXR swallowed).
  void finish();
  int error() const { return err_; }

 private:
  void flush();
  void put(const char* data, std::size_t n, std::uint64_t at);
  int fd_;
  std::vector<char> buf_;
  std::uint64_t buf_start_ = 0;  // file offset of buf_[0]
  int err_ = 0;
};

// Writes an OpenEXR file atomically (write_atomically_fd): write(os) constructs an Imf::OutputFile on
// os, writes the pixels and lets it be destroyed (the file is complete only then: ~OutputFile writes
// the line offset table). Any failure throws WriteError; the previous file is left as it was.
void write_exr_stream(const std::string& path, const std::function<void(Imf::OStream& os)>& write);

}  // namespace rendeq
