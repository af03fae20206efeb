#include "sitenav/grid/obstacle_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <vector>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace sitenav {
namespace {

// Column distance of a corner whose column (within the transform's rectangle) holds no site:
// large enough to lose against any site, small enough that its square plus a row offset squared
// fits an int64, and a power of two (exact as a float, where the column pass stores it).
constexpr std::int64_t kNoSite = std::int64_t{1} << 30;

// Exact 1-D squared Euclidean transform of the column distances g[0..n) (Meijster, Roerdink &
// Hesselink 2000, in integers): d2[x] = min over u of (x - u)^2 + g2[u], g2 = g^2. `s`, `t`: n
// entries. Int (T) must hold 2 n^2 + max g2 (int32 for a whole field of sides below 2^15).
template <class T>
void rowTransform(const T* g2, int n, T* d2, int* s, int* t) {
  const auto f = [g2](T x, int i) { return (x - i) * (x - i) + g2[i]; };
  int q = 0;
  s[0] = 0;
  t[0] = 0;
  for (int u = 1; u < n; ++u) {
    while (q >= 0 && f(t[q], s[q]) > f(t[q], u)) --q;
    if (q < 0) {
      q = 0;
      s[0] = u;
      continue;
    }
    // The last x where s[q] is at least as near as u: floor of the parabolas' intersection.
    const T num = T(u) * u - T(s[q]) * s[q] + g2[u] - g2[s[q]];
    const T den = 2 * T(u - s[q]);
    const T w = 1 + (num / den - ((num % den != 0 && num < 0) ? 1 : 0));
    if (w < n) {
      ++q;
      s[q] = u;
      t[q] = static_cast<int>(w);
    }
  }
  // Parabola s[k] is the lowest on [t[k], t[k + 1]) (t[0] = 0, t strictly increasing): a loop
  // without a branch per corner over each such run.
  for (int k = 0; k <= q; ++k) {
    const int lo = t[k], hi = k < q ? t[k + 1] : n, sk = s[k];
    const T gk = g2[sk];
    for (int u = lo; u < hi; ++u) d2[u] = (T(u) - sk) * (T(u) - sk) + gk;
  }
}

// The stored distance [cells] of a squared distance d2: min(sqrt(d2), cap) rounded down to a
// float (a lower bound), without a branch: the loops over a row vectorize (this file is built
// with -fno-math-errno -fno-trapping-math, which change no value, so that sqrt and the selects
// need no branch).
template <class T>
inline float cornerValue(T d2, double cap) {
  const double s = std::sqrt(static_cast<double>(d2));
  const double d = s < cap ? s : cap;
  const float fd = static_cast<float>(d);
  // Where fd > d, the next float towards 0: fd > d >= 1 is a positive normal float, and
  // fd * (1 - 2^-24) rounds to the float just below it (below a power of two too).
  const float below = fd * 0x1.fffffep-1f;
  return static_cast<double>(fd) > d ? below : fd;
}

// A corner row of the whole field in int32, from its upward column distances `up`: the
// downward column pass in floats (exact, as the integer pass of updateField: the frame keeps
// every distance below 2^15, and kNoSite + 1 rounds to kNoSite), in a loop that vectorizes; the
// row transform; the stored values into `out` (which may be `up`: it is read first).
struct NarrowRow {
  float* down;  // the downward distances of the row above, updated
  std::int32_t* g2;
  std::int32_t* d2;
  int* s;
  int* t;
  void run(const float* up, int n, double cap, float* out) const {
    for (int a = 0; a < n; ++a) {
      down[a] = up[a] == 0.0f ? 0.0f : std::min(down[a] + 1.0f, static_cast<float>(kNoSite));
      const auto g = static_cast<std::int32_t>(std::min(up[a], down[a]));
      g2[a] = g * g;
    }
    rowTransform(g2, n, d2, s, t);
    for (int a = 0; a < n; ++a) out[a] = cornerValue(d2[a], cap);
  }
};

}  // namespace

void* allocateGrid(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  void* p = nullptr;
  if (bytes >= 2 * kHuge) {
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    p = std::aligned_alloc(kHuge, rounded);
#ifdef __linux__
    if (p) madvise(p, rounded, MADV_HUGEPAGE);  // advice only: its failure changes nothing
#endif
  } else {
    p = std::malloc(bytes > 0 ? bytes : 1);
  }
  if (!p) throw std::bad_alloc();
  return p;
}

ObstacleField::ObstacleField(const GridMap& map, double cap_m)
    : pw_(map.width() + 2),
      ph_(map.height() + 2),
      resolution_(map.resolution()),
      origin_(map.origin()),
      cap_m_(cap_m) {
  if (!(cap_m > 0.0)) throw std::invalid_argument("ObstacleField: the cap must be > 0");
  occ_.reset(pw_, ph_);
  boundary_.reset(pw_, ph_);
  updateCells(map, CellRect{0, 0, pw_ - 1, ph_ - 1});
  dist_.resize(static_cast<std::size_t>(pw_ + 1) * static_cast<std::size_t>(ph_ + 1));
  updateField(CellRect{0, 0, pw_, ph_}, CellRect{0, 0, pw_, ph_});
}

std::size_t ObstacleField::bytesFor(std::size_t width, std::size_t height) {
  const std::size_t pw = width + 2, ph = height + 2;
  const std::size_t bits = 2 * 8 * ((pw + 63) / 64) * ph;  // occupancy and boundary
  return bits + sizeof(float) * (pw + 1) * (ph + 1);
}

void ObstacleField::updateCells(const GridMap& map, const CellRect& padded) {
  // Occupancy (padded cells) in the rectangle, a byte of the map per bit; then the boundary one
  // cell around it, a word at a time: occupied and not all four neighbours occupied.
  const std::uint64_t all = ~std::uint64_t{0};
  const auto bitsOf = [&](int lo, int hi, int base) {  // the bits lo .. hi of the word at base
    return (hi - base == 63 ? all : (std::uint64_t{1} << (hi - base + 1)) - 1) &
           (all << (lo - base));
  };
  for (int J = padded.j0; J <= padded.j1; ++J) {
    const bool frame_row = J == 0 || J == ph_ - 1;
    const std::uint8_t* cells = frame_row ? nullptr : &map.data()[map.index(0, J - 1)];
    std::uint64_t* row = &occ_.bits[static_cast<std::size_t>(J) * occ_.words];
    for (int k = padded.i0 >> 6; k <= padded.i1 >> 6; ++k) {
      const int base = k * 64, lo = std::max(padded.i0, base), hi = std::min(padded.i1, base + 63);
      std::uint64_t word = 0;
      for (int I = lo; I <= hi; ++I) {
        const bool o = frame_row || I == 0 || I == pw_ - 1 || cells[I - 1] != 0;
        word |= std::uint64_t{o} << (I - base);
      }
      const std::uint64_t m = bitsOf(lo, hi, base);
      row[k] = (row[k] & ~m) | (word & m);
    }
  }
  const CellRect b = padded.grown(1).clipped(pw_, ph_);
  const int words = occ_.words;
  // Bits beyond the padded width count as occupied (the outside).
  const std::uint64_t tail = (pw_ & 63) ? all << (pw_ & 63) : 0;
  const auto rowWord = [&](int J, int k) {
    if (J < 0 || J >= ph_ || k < 0 || k >= words) return all;
    return occ_.row(J)[k] | (k == words - 1 ? tail : 0);
  };
  for (int J = b.j0; J <= b.j1; ++J) {
    std::uint64_t* out = &boundary_.bits[static_cast<std::size_t>(J) * words];
    for (int k = b.i0 >> 6; k <= b.i1 >> 6; ++k) {
      const std::uint64_t c = rowWord(J, k);
      const std::uint64_t left = (c << 1) | (rowWord(J, k - 1) >> 63);   // bit I: cell I - 1
      const std::uint64_t right = (c >> 1) | (rowWord(J, k + 1) << 63);  // bit I: cell I + 1
      std::uint64_t bnd = occ_.row(J)[k] & ~(left & right & rowWord(J - 1, k) & rowWord(J + 1, k));
      // Only the bits of the rectangle change.
      const std::uint64_t m = bitsOf(std::max(b.i0, k * 64), std::min(b.i1, k * 64 + 63), k * 64);
      out[k] = (out[k] & ~m) | (bnd & m);
    }
  }
}

void ObstacleField::updateField(const CellRect& from, const CellRect& write) {
  // The point of an obstacle square nearest to a grid corner is a corner of that square, so the
  // exact distance to the squares is the distance to the nearest corner touching an occupied
  // cell (a site). Squared distances between corners are integers: a column pass (distance to
  // the nearest site in the column) and an exact integer row pass give them exactly, and the
  // stored value is min(sqrt(d2), cap) rounded down to float. The transform runs over the
  // corners `from` (every site that can matter to `write`) and stores the corners `write`.
  const int vw = pw_ + 1;
  const int fw = from.i1 - from.i0 + 1, fh = from.j1 - from.j0 + 1;
  // The column pass's upward distances, stored as floats (exact: below 2^24, or kNoSite): in the
  // field itself when it is rebuilt whole (each row is read before it is overwritten), else in
  // a buffer of the rectangle.
  const bool in_place = from == write && from == CellRect{0, 0, pw_, ph_};
  std::vector<float> local(in_place ? 0 : static_cast<std::size_t>(fw) * fh);
  const auto upRow = [&](int b) {
    return in_place ? &dist_[static_cast<std::size_t>(b) * vw]
                    : &local[static_cast<std::size_t>(b) * fw];
  };
  // Sites of corner row B: corner A touches padded cells A - 1 and A of rows B - 1 and B.
  const int words = (vw + 63) / 64;
  std::vector<std::uint64_t> cells(static_cast<std::size_t>(words)), site(cells.size());
  const auto siteRow = [&](int B) {
    for (int k = 0; k < words; ++k) {
      std::uint64_t c = 0;
      for (int J = B - 1; J <= B; ++J)
        c |= (J < 0 || J >= ph_ || k >= occ_.words) ? ~std::uint64_t{0} : occ_.row(J)[k];
      cells[static_cast<std::size_t>(k)] = c;
    }
    cells[static_cast<std::size_t>(pw_ >> 6)] |= std::uint64_t{1} << (pw_ & 63);  // cell pw_
    for (int k = 0; k < words; ++k) {  // site A = cell A | cell A - 1 (cell -1 occupied)
      const std::uint64_t c = cells[static_cast<std::size_t>(k)];
      site[static_cast<std::size_t>(k)] = c | (c << 1) | (k > 0 ? cells[k - 1] >> 63 : 1u);
    }
  };
  const auto isSite = [&](int A) {
    return (site[static_cast<std::size_t>(A >> 6)] >> (A & 63)) & 1u;
  };
  for (int b = 0; b < fh; ++b) {
    siteRow(from.j0 + b);
    float* up = upRow(b);
    const float* below = b > 0 ? upRow(b - 1) : nullptr;
    for (int a = 0; a < fw; ++a) {
      const std::int64_t prev = below ? static_cast<std::int64_t>(below[a]) : kNoSite - 1;
      up[a] = isSite(from.i0 + a) ? 0.0f : static_cast<float>(std::min(prev + 1, kNoSite));
    }
  }
  const double cap = cap_m_ / resolution_;  // [cells]
  // Without kNoSite and with sides below 2^15 every sum fits an int32 (twice as fast).
  const bool narrow = in_place && vw < (1 << 15) && ph_ + 1 < (1 << 15);
  std::vector<std::int64_t> down(static_cast<std::size_t>(fw), kNoSite), g2(down.size()),
      d2(down.size());
  std::vector<std::int32_t> g2n(narrow ? down.size() : 0), d2n(g2n.size());
  std::vector<float> down_f(g2n.size(), static_cast<float>(kNoSite));
  std::vector<int> s(down.size()), t(down.size());
  for (int b = fh - 1; b >= 0; --b) {
    const float* up = upRow(b);
    if (narrow) {  // (from = write: every corner of the row)
      NarrowRow{down_f.data(), g2n.data(), d2n.data(), s.data(), t.data()}.run(
          up, fw, cap, &dist_[static_cast<std::size_t>(from.j0 + b) * vw]);
      continue;
    }
    for (int a = 0; a < fw; ++a) {
      const auto u = static_cast<std::int64_t>(up[a]);
      down[a] = u == 0 ? 0 : std::min(down[a] + 1, kNoSite);
      const std::int64_t g = std::min(u, down[a]);
      g2[a] = g * g;
    }
    const int B = from.j0 + b;
    if (B < write.j0 || B > write.j1) continue;
    float* out = &dist_[static_cast<std::size_t>(B) * vw];
    rowTransform(g2.data(), fw, d2.data(), s.data(), t.data());
    for (int A = write.i0; A <= write.i1; ++A) out[A] = cornerValue(d2[A - from.i0], cap);
  }
}

ObstacleField ObstacleField::withChanges(const GridMap& map, const CellRect& changed) const {
  if (map.width() + 2 != pw_ || map.height() + 2 != ph_ || map.resolution() != resolution_ ||
      map.origin() != origin_)
    throw std::invalid_argument(
        "ObstacleField::withChanges: the changed map has another size or frame");
  if (!std::isfinite(cap_m_) || dist_.empty()) return ObstacleField(map, cap_m_);
  ObstacleField out = *this;
  const CellRect cells =
      CellRect{changed.i0 + 1, changed.j0 + 1, changed.i1 + 1, changed.j1 + 1}.clipped(pw_, ph_);
  if (cells.empty()) return out;
  out.updateCells(map, cells);
  // A changed cell changes the sites at its four corners; a corner's capped distance depends
  // only on the sites within the cap, so the corners within the cap of those sites are
  // rewritten from the sites within the cap of them.
  const int c = static_cast<int>(std::ceil(cap_m_ / resolution_)) + 1;
  const CellRect sites{cells.i0, cells.j0, cells.i1 + 1, cells.j1 + 1};
  const CellRect write = sites.grown(c).clipped(pw_ + 1, ph_ + 1);
  out.updateField(write.grown(c).clipped(pw_ + 1, ph_ + 1), write);
  return out;
}

}  // namespace sitenav
