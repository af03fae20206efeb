#pragma once
/// \file The one way sitenav reads an input file: bounded in memory and time. Only regular files
/// are read (a directory, a device such as /dev/zero, a pipe or a socket is refused at once), and
/// never more bytes than the caller's limit: a file over it is refused before a byte is read.
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>

namespace sitenav {

/// Byte limits of the files sitenav reads (docs/FORMATS.md, "Limits").
namespace file_limits {
/// YAML settings: vehicle, planner configuration, scenario, ROS map_server YAML.
inline constexpr std::size_t kSettings = std::size_t{1} << 20;  // 1 MiB
/// Tables of queries: MovingAI `.scen`, the batch query CSV.
inline constexpr std::size_t kTable = std::size_t{64} << 20;  // 64 MiB
/// A text map (`.grid`, MovingAI `.map`) of at most `max_cells` cells: one byte per cell plus
/// line ends (CRLF), and 1 MiB of header and comments.
inline constexpr std::size_t textMap(std::size_t max_cells) {
  return max_cells > (std::size_t{1} << 40) ? std::size_t{1} << 41
                                            : 2 * max_cells + (std::size_t{1} << 20);
}
}  // namespace file_limits

/// An open regular file. \throws InputError naming the path when it is missing, unreadable, a
/// directory or not a regular file.
class InputFile {
 public:
  explicit InputFile(const std::string& path);
  const std::string& path() const { return path_; }
  /// The size the file system reports [bytes].
  std::size_t size() const { return size_; }
  /// Reads up to `n` more bytes (fewer at the end of the file). \throws InputError on a read error
  std::string read(std::size_t n);
  /// read(n), appended to `out` (no second buffer and no copy as it grows: room for what the
  /// file still holds is reserved first).
  void readAppend(std::string& out, std::size_t n);
  /// The C stream (for libraries that read incrementally, e.g. libpng), positioned after the
  /// bytes read so far.
  std::FILE* stream() const { return file_.get(); }
  /// Moves back to the first byte.
  void rewind();

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string path_;
  std::size_t size_ = 0;
  std::unique_ptr<std::FILE, Closer> file_;
};

/// Reads a whole regular file of at most `max_bytes`. \throws InputError naming the path when it
/// cannot be read, is not a regular file, or is larger than the limit (the limit is named).
std::string readFileBytes(const std::string& path, std::size_t max_bytes);

}  // namespace sitenav
