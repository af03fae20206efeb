#include "yaml_fields.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <vector>

#include "map_io_detail.hpp"
#include "sitenav/core/pose.hpp"
#include "sitenav/io/error.hpp"
#include "sitenav/io/numbers.hpp"
#include "yaml_util.hpp"

namespace sitenav::detail {

namespace {

std::string num(double v) { return shortestDecimal(v); }

std::string rule(double lo, double hi, bool lo_open) {
  return std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + "]";
}

}  // namespace

Fields::Fields(const YAML::Node& node, std::string source, std::string prefix, bool allow_empty)
    : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {
  if ((!node_ || node_.IsNull()) && allow_empty) return;
  if (!node_ || !node_.IsMap())
    throw InputError(source_, (prefix_.empty() ? std::string("top level") : prefix_) +
                                  ": expected a mapping of keys");
}

void Fields::fail(const std::string& key, const std::string& what) const {
  throw InputError(source_, name(key) + ": " + what);
}

std::string Fields::name(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void Fields::onlyKeys(std::initializer_list<const char*> allowed) const {
  onlyKeys(std::vector<const char*>(allowed));
}

void Fields::onlyKeys(const std::vector<const char*>& allowed) const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string("(complex key)");
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (ok) continue;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    const std::string printable = quote(name(k), 80);  // 'name' with control bytes as '?'
    throw InputError(source_, printable.substr(1, printable.size() - 2) +
                                  ": unknown key (expected one of: " + list + ")");
  }
}

bool Fields::has(const char* key) const { return node_ && node_.IsMap() && node_[key]; }

void Fields::requireKeys(std::initializer_list<const char*> keys) const {
  for (const char* k : keys)
    if (!has(k)) fail(k, "missing");
}

YAML::Node Fields::child(const char* key) const { return node_[key]; }

double Fields::number(const char* key) const {
  const YAML::Node v = node_[key];
  if (!v.IsScalar()) fail(key, "expected a number");
  if (!isPlainScalar(v)) fail(key, "expected a number, got the string " + quote(v.Scalar()));
  double d = 0.0;
  if (!parseDecimal(trim(v.Scalar()), d))
    fail(key, "expected a finite decimal number, got " + quote(v.Scalar()));
  return d;
}

void Fields::range(const char* key, double& out, double lo, double hi, bool lo_open) const {
  if (!has(key)) return;
  const double d = number(key);
  if ((lo_open ? d <= lo : d < lo) || d > hi)
    fail(key, "must be " + rule(lo, hi, lo_open) + ", got " + quote(node_[key].Scalar()));
  out = d;
}

void Fields::range(const char* key, std::optional<double>& out, double lo, double hi,
                   bool lo_open) const {
  if (!has(key)) return;
  double d = 0.0;
  range(key, d, lo, hi, lo_open);
  out = d;
}

void Fields::angleDeg(const char* key, double& rad, double lo, double hi, bool lo_open) const {
  if (!has(key)) return;
  double deg = 0.0;
  range(key, deg, lo, hi, lo_open);
  rad = deg2rad(deg);
}

std::int64_t Fields::integerValue(const char* key, std::int64_t lo, std::int64_t hi) const {
  const YAML::Node v = node_[key];
  std::int64_t k = 0;
  if (!isPlainScalar(v) || !parseInteger(trim(v.Scalar()), lo, hi, k))
    fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]" +
                  (v.IsScalar() ? ", got " + quote(v.Scalar()) : std::string()));
  return k;
}

void Fields::integer(const char* key, int& out, std::int64_t lo, std::int64_t hi) const {
  if (has(key)) out = static_cast<int>(integerValue(key, lo, hi));
}

void Fields::integer(const char* key, std::size_t& out, std::int64_t lo, std::int64_t hi) const {
  if (has(key)) out = static_cast<std::size_t>(integerValue(key, lo, hi));
}

void Fields::integer(const char* key, std::optional<int>& out, std::int64_t lo,
                     std::int64_t hi) const {
  if (has(key)) out = static_cast<int>(integerValue(key, lo, hi));
}

void Fields::unsignedInteger(const char* key, std::uint64_t& out) const {
  if (!has(key)) return;
  const YAML::Node v = node_[key];
  std::uint64_t u = 0;
  if (!isPlainScalar(v) || !parseUnsigned(trim(v.Scalar()), UINT64_MAX, u))
    fail(key, "must be an integer in [0, 18446744073709551615]" +
                  (v.IsScalar() ? ", got " + quote(v.Scalar()) : std::string()));
  out = u;
}

void Fields::boolean(const char* key, bool& out) const {
  if (!has(key)) return;
  const YAML::Node v = node_[key];
  bool b = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) fail(key, "expected true or false");
  out = b;
}

std::string Fields::text(const char* key) const {
  const YAML::Node v = node_[key];
  if (!v || !v.IsScalar() || v.Scalar().empty()) fail(key, "expected a non-empty string");
  return v.Scalar();
}

void Fields::numberList(const char* key, std::vector<double>& out, double lo, double hi,
                        bool lo_open, std::size_t max_items, bool non_empty) const {
  if (!has(key)) return;
  const YAML::Node s = node_[key];
  const std::string what = "expected a list of at most " + std::to_string(max_items) + " numbers " +
                           rule(lo, hi, lo_open);
  if (!s.IsSequence() || s.size() > max_items || (non_empty && s.size() == 0)) fail(key, what);
  std::vector<double> list;
  for (const auto& e : s) {
    double d = 0.0;
    if (!isPlainScalar(e) || !parseDecimal(trim(e.Scalar()), d) || (lo_open ? d <= lo : d < lo) ||
        d > hi)
      fail(key, what + (e.IsScalar() ? ", got " + quote(e.Scalar()) : std::string()));
    list.push_back(d);
  }
  out = std::move(list);
}

void Fields::integerList(const char* key, std::vector<int>& out, int lo, int hi,
                         std::size_t max_items) const {
  if (!has(key)) return;
  const YAML::Node s = node_[key];
  const std::string what = "expected a list of at most " + std::to_string(max_items) +
                           " integers in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!s.IsSequence() || s.size() > max_items) fail(key, what);
  std::vector<int> list;
  for (const auto& e : s) {
    std::int64_t k = 0;
    if (!isPlainScalar(e) || !parseInteger(trim(e.Scalar()), lo, hi, k))
      fail(key, what + (e.IsScalar() ? ", got " + quote(e.Scalar()) : std::string()));
    list.push_back(static_cast<int>(k));
  }
  out = std::move(list);
}

}  // namespace sitenav::detail
