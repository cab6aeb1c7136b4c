#pragma once
// Writing images and reports: OpenEXR (linear float RGB), PNG previews and whole files written
// atomically (docs/rendering.md, "Outputs are never lost"): into an exclusive temporary file beside
// the target, fsync'ed and renamed into place, so an existing output is never half overwritten and no
// input is.
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>
#include "rendeq/film/image.hpp"

namespace rendeq {

// Bad usage or bad input (an output that names an input, cannot be created, ...): exit code 2.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A failure while writing an output that passed the checks (disk full, file too large, I/O error).
// Not derived from IoError: it is a failure during the work, exit code 1 (docs/robustness.md,
// "Errors and exit codes"); the previous file at the path, if any, is left as it was.
struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws IoError if a file cannot be created at `path` (checked before a long render starts): creates
// and removes an exclusive temporary file with a random name in the target's directory.
void check_writable(const std::string& path);
// Checks every non-empty output before a long run. Refuses (IoError naming both paths) an output that
// names an input or another output: paths are compared resolved (parent directory made canonical,
// symlinks followed) and, where the files exist, by (device, inode), so ./a, dir/../a, symlinks and
// hard links all match. Refuses an output that exists and is not a regular file (device, FIFO,
// directory, socket). Then check_writable.
void check_outputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);
// The name says the format (docs/rendering.md, "Outputs are never lost"): throws IoError unless `path`
// ends in `ext` (".exr" or ".png", any case), so `-o out.png` never gets EXR bytes nor `--png x.exr` PNG
// bytes. `option` names the option in the message ("-o", "--png").
void check_image_name(const std::string& path, const std::string& option, const std::string& ext);

// The file an output path really writes: the canonical parent directory + file name, with a symlink at
// the end followed (to a regular file or to a name that does not exist yet, in an existing directory),
// so writing through a symlink replaces the content of its target and leaves the symlink in place.
// Throws IoError if the name is no file name, the directory does not exist or the symlinks loop.
std::string resolve_output(const std::string& path);

// Runs write(fd) on an exclusive temporary file beside resolve_output(path), then fsyncs it, renames it
// onto that path and fsyncs the directory (best effort). The temporary file is ".NAME.<random>.tmp",
// created with O_CREAT|O_EXCL|O_NOFOLLOW, mode that of the existing target (else 0666 & ~umask),
// written only through fd (never reopened by name) and removed on every error path. Errors of the
// write (write() failing, an exception from `write`, a target that is no longer a regular file) throw
// WriteError naming the path.
void write_atomically_fd(const std::string& path, const std::function<void(int fd)>& write);
// The same for writers that need a file name (e.g. Imf::OutputFile(tmp.c_str(), ...)): `tmp` is the
// exclusive temporary file, already created (empty) with the mode above, and the writer reopens it by
// name; before the rename it must still be the file rendeq created (same inode), else WriteError. Such
// a writer's own buffered write errors may go unseen: prefer write_atomically_fd (for EXR:
// write_exr_stream in src/io/exr_stream.hpp).
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);

// For a signal handler about to _exit: unlinks the temporary files of the writes in progress (a
// fixed-size table of paths registered while a write runs; unlink() only, async-signal-safe). A write
// that continues afterwards fails; call it only right before the process ends.
void remove_pending_temporaries() noexcept;

// Removes the temporaries that writes of `path` left behind when their process was killed (kill -9,
// power loss): regular files of this user beside resolve_output(path) named exactly as make_temp
// names them, ".NAME.<12 hex digits>.tmp", that no process holds. A write holds flock(LOCK_EX) on
// its temporary from its creation to its rename (locks end with their process: flock(2)), so the
// temporary of a write still running in another process is never touched. Returns the paths
// removed; never throws (what cannot be removed stays).
std::vector<std::string> remove_stale_temporaries(const std::string& path) noexcept;

// An exclusive temporary file beside a (resolved) target: what write_atomically* use.
struct TempFile {
  int fd = -1;
  std::string path;
};
// Creates ".NAME.<12 random hex digits>.tmp" in target's directory with open(O_CREAT|O_EXCL|O_NOFOLLOW|
// O_WRONLY|O_CLOEXEC) (a new name on EEXIST), mode as described above. Throws IoError.
TempFile create_temp_beside(const std::string& target);
// open(path, O_CREAT|O_EXCL|O_NOFOLLOW|O_WRONLY|O_CLOEXEC, mode): fails (-1, errno EEXIST) on any
// existing name, a symlink included, so a planted symlink is never followed.
int open_exclusive(const std::string& path, unsigned mode);

// `s` if it is valid UTF-8, else `s` with every byte that is not part of a valid UTF-8 sequence
// written as the four characters \xHH (paths are bytes; JSON strings are UTF-8).
std::string utf8_or_escaped(const std::string& s);

struct ExrLayer {
  std::string prefix;  // "" for R,G,B; e.g. "variance." for variance.R, variance.G, variance.B
  const Image* image;
};
// Linear float32 RGB with Rec.709/sRGB chromaticities and string attributes in the header.
void write_exr(const std::string& path, const std::vector<ExrLayer>& layers,
               const std::map<std::string, std::string>& attributes = {});
// Reads the R,G,B channels with the given prefix; the attributes (string ones) if asked.
Image read_exr(const std::string& path, const std::string& prefix = "",
               std::map<std::string, std::string>* attributes = nullptr);

// 8-bit sRGB preview: colour * 2^exposure, clamped, sRGB transfer curve [IEC 61966-2-1].
void write_png(const std::string& path, const Image& img, float exposure = 0.f);
void write_png_rgb8(const std::string& path, int w, int h, const std::vector<unsigned char>& rgb);
std::vector<unsigned char> to_srgb8(const Image& img, float exposure = 0.f);

void write_text(const std::string& path, const std::string& text);

}  // namespace rendeq
