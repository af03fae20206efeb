#pragma once
// Typed, range-checked reading of one YAML mapping (internal to sitenav_io). Every setting file
// (vehicle, planner, scenario and its sections) reads its keys through this one class, so every
// number follows one rule (sitenav/io/numbers.hpp) and every error reads `<file>: <key>: ...`.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace sitenav::detail {

class Fields {
 public:
  /// `node` must be a mapping; a null or absent node is an empty mapping when `allow_empty`.
  Fields(const YAML::Node& node, std::string source, std::string prefix, bool allow_empty = true);

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// `prefix.key` (or `key` at the top level).
  std::string name(const std::string& key) const;
  const std::string& source() const { return source_; }

  /// Refuses any key not in `allowed`, listing the allowed ones.
  void onlyKeys(std::initializer_list<const char*> allowed) const;
  void onlyKeys(const std::vector<const char*>& allowed) const;
  bool has(const char* key) const;
  /// Fails with "<key>: missing" for the first of `keys` that is absent.
  void requireKeys(std::initializer_list<const char*> keys) const;
  YAML::Node child(const char* key) const;

  /// The key's value as a plain decimal number. \throws InputError when it is not one.
  double number(const char* key) const;
  /// Optional number in [lo, hi] (or (lo, hi] when `lo_open`); `out` is left alone when absent.
  void range(const char* key, double& out, double lo, double hi, bool lo_open = false) const;
  void range(const char* key, std::optional<double>& out, double lo, double hi,
             bool lo_open = false) const;
  /// Optional angle given in degrees (key `*_deg`) in [lo, hi] / (lo, hi]; `rad` holds radians.
  void angleDeg(const char* key, double& rad, double lo, double hi, bool lo_open = false) const;
  /// Optional integer in [lo, hi].
  void integer(const char* key, int& out, std::int64_t lo, std::int64_t hi) const;
  void integer(const char* key, std::size_t& out, std::int64_t lo, std::int64_t hi) const;
  void integer(const char* key, std::optional<int>& out, std::int64_t lo, std::int64_t hi) const;
  /// Optional unsigned 64-bit integer (seeds).
  void unsignedInteger(const char* key, std::uint64_t& out) const;
  void boolean(const char* key, bool& out) const;
  /// A required non-empty string.
  std::string text(const char* key) const;
  /// An optional list of numbers, each in [lo, hi] (or (lo, hi]), at most `max_items`.
  void numberList(const char* key, std::vector<double>& out, double lo, double hi, bool lo_open,
                  std::size_t max_items, bool non_empty) const;
  /// An optional list of integers, each in [lo, hi], at most `max_items`.
  void integerList(const char* key, std::vector<int>& out, int lo, int hi,
                   std::size_t max_items) const;

 private:
  std::int64_t integerValue(const char* key, std::int64_t lo, std::int64_t hi) const;
  YAML::Node node_;
  std::string source_;
  std::string prefix_;
};

/// One key of a settings struct T: its name, the member it sets and (numbers) its range. A
/// section read through a table of these names each key once, for the allowed list and the read.
template <class T>
struct KeySpec {
  const char* key;
  std::variant<double T::*, int T::*, bool T::*> member;
  double lo = 0.0, hi = 0.0;
  bool lo_open = false;  ///< (lo, hi] instead of [lo, hi]
};

/// Refuses keys outside `table` and `other` (keys the caller reads itself), then reads every
/// key of `table` present into `out`.
template <class T>
void readKeys(const Fields& f, const std::vector<KeySpec<T>>& table, T& out,
              std::initializer_list<const char*> other = {}) {
  std::vector<const char*> allowed(other);
  for (const KeySpec<T>& k : table) allowed.push_back(k.key);
  f.onlyKeys(allowed);
  for (const KeySpec<T>& k : table) {
    if (auto* d = std::get_if<double T::*>(&k.member))
      f.range(k.key, out.**d, k.lo, k.hi, k.lo_open);
    else if (auto* i = std::get_if<int T::*>(&k.member))
      f.integer(k.key, out.**i, static_cast<std::int64_t>(k.lo), static_cast<std::int64_t>(k.hi));
    else
      f.boolean(k.key, out.*std::get<bool T::*>(k.member));
  }
}

}  // namespace sitenav::detail
