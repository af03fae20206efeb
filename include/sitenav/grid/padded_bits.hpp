#pragma once
/// \file One bit per cell of a map with a one-cell frame (padded cells), rows of whole 64-bit
/// words, so that set bits are found and dilated a word at a time: the footprint checker's
/// obstacle masks, the input of the planner's axle cells.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sitenav {

/// Bits of padded cells (I, J), I in [0, width), J in [0, height): bit I & 63 of word I >> 6 of
/// row J.
struct PaddedBits {
  int width = 0;   ///< padded width [cells] (the map's + 2)
  int height = 0;  ///< padded height [cells]
  int words = 0;   ///< per row
  std::vector<std::uint64_t> bits;

  void reset(int w, int h) {
    width = w;
    height = h;
    words = (w + 63) / 64;
    bits.assign(static_cast<std::size_t>(words) * static_cast<std::size_t>(h), 0);
  }
  const std::uint64_t* row(int j) const { return &bits[static_cast<std::size_t>(j) * words]; }
  bool test(int i, int j) const { return (row(j)[i >> 6] >> (i & 63)) & 1u; }
  void set(int i, int j, bool v) {
    std::uint64_t& w = bits[static_cast<std::size_t>(j) * words + (i >> 6)];
    const std::uint64_t m = std::uint64_t{1} << (i & 63);
    w = v ? (w | m) : (w & ~m);
  }
};

}  // namespace sitenav
