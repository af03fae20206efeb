// Plain decimal numbers: the one rule of docs/FORMATS.md "Numbers".
#include "sitenav/io/numbers.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

namespace sitenav {

namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// True when `s` is a plain decimal: sign, digits with an optional point, optional exponent.
bool plainDecimal(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && isDigit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && isDigit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && isDigit(s[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

}  // namespace

bool parseDecimal(std::string_view text, double& out) {
  if (text.empty() || text.size() > 400 || !plainDecimal(text)) return false;
  const std::string copy(text);
  char* end = nullptr;
  const double v = std::strtod(copy.c_str(), &end);
  // Overflow gives +-HUGE_VAL (refused); underflow gives the nearest double, which is kept.
  if (end != copy.c_str() + copy.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parseInteger(std::string_view text, std::int64_t lo, std::int64_t hi, std::int64_t& out) {
  if (text.empty()) return false;
  const char* b = text.data();
  const char* e = text.data() + text.size();
  if (*b == '+') ++b;
  if (b == e || (*b == '-' && b + 1 == e)) return false;
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e || v < lo || v > hi) return false;
  out = v;
  return true;
}

bool parseUnsigned(std::string_view text, std::uint64_t hi, std::uint64_t& out) {
  if (text.empty() || !isDigit(text.front())) return false;
  std::uint64_t v = 0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size() || v > hi) return false;
  out = v;
  return true;
}

}  // namespace sitenav
