#pragma once
// Input safety for the scene loader and the image readers (docs/robustness.md, "Errors and exit codes"),
// the layer below io and scene (docs/layout.md): reading an input file without hanging on a FIFO or
// reading a device forever, echoing input text in messages without control bytes, and a bounded
// "did you mean" suggester.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rendeq {

// Why an input file could not be read; what() is the predicate of "FILE ...", e.g. "does not exist",
// "is a directory", "is not a regular file (a FIFO)", "is 70000000 bytes, more than the limit of
// 64 MiB for a scene file".
struct InputFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Size limits. A scene file holds at most inline geometry; an OBJ may hold tens of millions of
// triangles (155 MB files exist), so its limit only guards against reading without end.
inline constexpr std::uint64_t kMaxSceneBytes = 64ull << 20;  // 64 MiB
inline constexpr std::uint64_t kMaxMtlBytes = 256ull << 20;   // 256 MiB
inline constexpr std::uint64_t kMaxObjBytes = 8ull << 30;     // 8 GiB
// PLY, STL and glTF files are read whole by Assimp (and parsed into its own structures), so their
// limit is lower; a .glb's chunk lengths must also fit in the file (docs/meshes.md).
inline constexpr std::uint64_t kMaxAssimpBytes = 2ull << 30;  // 2 GiB

// The whole content of the regular file `path`. The type is checked with stat() before the file is
// opened (a FIFO, device, socket or directory is refused, never opened, so nothing blocks), the file
// is opened with O_NONBLOCK and checked again with fstat() (it may have been replaced in between),
// and at most `max_bytes` are read. `kind` names the file in the size message ("scene file").
// Throws InputFileError.
std::string read_input_file(const std::string& path, std::uint64_t max_bytes, const char* kind);

// Throws InputFileError unless `path` names a regular file, checked with stat() (never opened, so a
// FIFO does not block): for readers that open the file by name themselves (OpenEXR's
// Imf::InputFile for partial renders, checkpoints and compared images; Assimp's IOSystem).
void check_input_file(const std::string& path);

// The same file read in pieces, with the same checks (an OBJ streams to its parser without ever being
// whole in memory). Throws InputFileError.
class InputFile {
 public:
  InputFile(const std::string& path, std::uint64_t max_bytes, const char* kind);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  std::uint64_t size_at_open() const { return size_; }
  // Up to n bytes into buf; 0 at the end. More than max_bytes in all is an error.
  std::size_t read(char* buf, std::size_t n);

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0, got_ = 0, max_;
  const char* kind_;
};

// The directories a scene may read files from (docs/scene-format.md, "Files a scene reads"): the scene
// file's own directory and the allowed paths (--allow-path, allow_paths=), all canonical (symlinks
// resolved). A file is allowed if its canonical path lies under one of them, so neither "../x", an
// absolute path nor a symlink leads out of them.
class InputRoots {
 public:
  // `scene` is the scene file's path ("" or a bare name: the current directory). Throws InputFileError
  // ("allowed path 'X' does not exist (...)") for an allowed path that cannot be resolved.
  InputRoots(const std::string& scene, const std::vector<std::string>& allowed);
  // "" if `p` may be read; else the predicate of "FILE ...": "is outside the scene's directory '/a'
  // (a scene reads only files under its directory; allow another with --allow-path)".
  std::string problem(const std::filesystem::path& p) const;

 private:
  std::vector<std::filesystem::path> roots_;  // [0] the scene's directory
};

// `s` with every control byte (< 0x20, 0x7f) and every byte that is not part of valid UTF-8 written
// as \xNN, so that a message stays one line and sends nothing to the terminal.
std::string printable(std::string_view s);
// printable(s), cut after `max` bytes (at a character boundary) with "... (N bytes)" appended.
std::string shown(std::string_view s, std::size_t max = 64);

// The candidate closest to `name` in Levenshtein distance, if within max(3, |name|/2); "" if none.
// Bounded: names or candidates longer than kMaxSuggestLength get no suggestion, at most
// kMaxSuggestCandidates candidates are compared, and a comparison stops once its distance exceeds
// the best so far. Cost at most kMaxSuggestCandidates * 64^2 steps.
inline constexpr std::size_t kMaxSuggestLength = 64, kMaxSuggestCandidates = 10000;
std::string suggest_name(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace rendeq
