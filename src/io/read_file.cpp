// The bounded file reader: regular files only, never more than the caller's limit.
#include "sitenav/io/read_file.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "sitenav/io/error.hpp"

namespace sitenav {

namespace {

std::string byteCount(std::size_t n) {
  if (n >= (std::size_t{1} << 20) && n % (std::size_t{1} << 20) == 0)
    return std::to_string(n >> 20) + " MiB";
  return std::to_string(n) + " bytes";
}

const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

InputFile::InputFile(const std::string& path) : path_(path) {
  if (path.empty()) throw InputError("(empty path)", "no file name given");
  struct stat st {};
  // stat() before open(): opening a pipe without a writer would block.
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode))
    throw InputError(path, std::string("is ") + kindOf(st.st_mode) +
                               ", not a regular file (only regular files are read)");
  file_.reset(std::fopen(path.c_str(), "rb"));
  if (!file_)
    throw InputError(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  size_ = static_cast<std::size_t>(st.st_size);
}

std::string InputFile::read(std::size_t n) {
  std::string out;
  readAppend(out, n);
  return out;
}

void InputFile::readAppend(std::string& out, std::size_t n) {
  const std::size_t start = out.size();
  // `n` is often a limit rather than a size: reserve what the file holds (one byte more shows
  // a file that grew since stat()), so that the chunks below never move the buffer.
  const long at = std::ftell(file_.get());
  const std::size_t left = at >= 0 && static_cast<std::size_t>(at) <= size_
                               ? size_ - static_cast<std::size_t>(at) + 1
                               : 0;
  out.reserve(start + std::min(n, left));
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  while (out.size() - start < n) {
    const std::size_t want = std::min(kChunk, n - (out.size() - start));
    const std::size_t old = out.size();
    out.resize(old + want);
    const std::size_t got = std::fread(out.data() + old, 1, want, file_.get());
    out.resize(old + got);
    if (got < want) {
      if (std::ferror(file_.get())) throw InputError(path_, "read error");
      break;
    }
  }
}

void InputFile::rewind() { std::rewind(file_.get()); }

std::string readFileBytes(const std::string& path, std::size_t max_bytes) {
  InputFile f(path);
  if (f.size() > max_bytes)
    throw InputError(path, "file of " + std::to_string(f.size()) + " bytes exceeds the limit of " +
                               byteCount(max_bytes) + " for this kind of file");
  // One byte more than the limit tells a file that grew since stat() from one that did not.
  std::string bytes = f.read(max_bytes + 1);
  if (bytes.size() > max_bytes)
    throw InputError(
        path, "file exceeds the limit of " + byteCount(max_bytes) + " for this kind of file");
  return bytes;
}

}  // namespace sitenav
