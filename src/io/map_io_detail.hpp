#pragma once
// Small text helpers shared by the map and scenario parsers (internal to sitenav_io).
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sitenav/io/numbers.hpp"

namespace sitenav::detail {

/// Splits text into lines; accepts "\n" and "\r\n" endings (a trailing '\r' is dropped). Stops
/// after `max_lines + 1` lines, so that a caller can refuse a file with too many lines without
/// holding them all.
inline std::vector<std::string_view> splitLines(std::string_view text,
                                                std::size_t max_lines = std::size_t(-1) - 1) {
  std::vector<std::string_view> lines;
  std::size_t pos = 0;
  while (pos < text.size() && lines.size() <= max_lines) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    pos = end + 1;
  }
  return lines;
}

inline bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

/// Whitespace-separated words.
inline std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    std::size_t j = i;
    while (j < s.size() && !isSpace(s[j])) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

/// The fields of a line separated by `sep`, each trimmed (empty fields kept).
inline std::vector<std::string_view> splitFields(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = line.find(sep, pos);
    out.push_back(trim(line.substr(pos, end == std::string_view::npos ? end : end - pos)));
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return out;
}

/// A whole word as a finite plain decimal (sitenav/io/numbers.hpp: one rule everywhere).
inline bool parseDouble(std::string_view s, double& out) { return parseDecimal(s, out); }

/// A whole word as an int (decimal, optional sign).
inline bool parseInt(std::string_view s, int& out) {
  std::int64_t v = 0;
  if (!parseInteger(s, INT32_MIN, INT32_MAX, v)) return false;
  out = static_cast<int>(v);
  return true;
}

/// The first whitespace-delimited token at `pos` (for messages about a bad field).
inline std::string_view tokenAt(std::string_view s, std::size_t pos) {
  if (pos >= s.size()) return {};
  std::size_t e = pos;
  while (e < s.size() && !isSpace(s[e]) && s[e] != '\n' && e - pos < 40) ++e;
  return s.substr(pos, e - pos);
}

/// `text` without a leading UTF-8 byte order mark (EF BB BF, as an Excel or Notepad export
/// writes it): every text format accepts one (docs/FORMATS.md, "Limits and ranges").
inline std::string_view withoutBom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

/// The line list of a text file of at most `max_lines` lines (a leading byte order mark
/// dropped). \throws InputError naming `source`
std::vector<std::string_view> splitLinesAtMost(std::string_view text, std::size_t max_lines,
                                               const std::string& source);

/// The shortest decimal that reads back as `v` (round trip), for files and messages.
inline std::string shortestDecimal(double v) {
  char buf[64];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : std::string("0");
}

/// Refuses a map resolution or origin outside map_limits, naming `source` and the key.
void checkMapGeometry(double resolution, double origin_x, double origin_y,
                      const std::string& source, const std::string& resolution_key,
                      const std::string& origin_key);

/// Refuses a map of `w` x `h` cells over the options' limits, naming `source`.
void checkMapSize(std::size_t w, std::size_t h, std::size_t max_cells, std::size_t max_side,
                  const std::string& source, const char* what = "map");

/// Printable excerpt of untrusted text for error messages.
inline std::string quote(std::string_view s, std::size_t max_len = 40) {
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < max_len; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  }
  if (s.size() > max_len) out += "...";
  return out + "'";
}

}  // namespace sitenav::detail
