#include "sitenav/grid/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace sitenav {

std::size_t TwoQueueDistanceField::compute(const PaddedMask& mask, std::size_t source,
                                           std::vector<float>& out, float max_key,
                                           std::size_t until, float until_scale,
                                           float until_extra) {
  out.assign(mask.size(), kUnreachable);
  if (source >= mask.size() || mask.free[source] == 0) return 0;
  const std::ptrdiff_t pw = mask.stride;
  const std::uint8_t* fr = mask.free.data();
  float* dist = out.data();
  orth_.clear();
  diag_.clear();
  std::size_t ho = 0, hd = 0;  // queue heads (the vectors keep their capacity between calls)
  constexpr float kDiag = 1.41421356237f;
  dist[source] = 0.0f;
  orth_.push_back({0.0f, static_cast<std::uint32_t>(source)});
  std::size_t settled = 0;
  while (ho < orth_.size() || hd < diag_.size()) {
    Entry e;
    if (hd >= diag_.size() || (ho < orth_.size() && orth_[ho].key <= diag_[hd].key))
      e = orth_[ho++];
    else
      e = diag_[hd++];
    if (e.key > dist[e.cell]) continue;  // stale: improved after this push
    if (e.key > max_key) break;          // everything closer than max_key is settled
    ++settled;
    if (e.cell == until) max_key = std::min(max_key, until_scale * e.key + until_extra);
    const std::ptrdiff_t u = e.cell;
    const float dn = e.key + 1.0f, dd = e.key + kDiag;
    const bool E = fr[u + 1] != 0, W = fr[u - 1] != 0, N = fr[u + pw] != 0, S = fr[u - pw] != 0;
    auto relax = [&](std::ptrdiff_t v, float nd, std::vector<Entry>& q) {
      if (nd < dist[v]) {
        dist[v] = nd;
        q.push_back({nd, static_cast<std::uint32_t>(v)});
      }
    };
    if (E) relax(u + 1, dn, orth_);
    if (W) relax(u - 1, dn, orth_);
    if (N) relax(u + pw, dn, orth_);
    if (S) relax(u - pw, dn, orth_);
    // A diagonal move needs both orthogonal neighbours free (no corner cutting).
    if (E && N && fr[u + pw + 1]) relax(u + pw + 1, dd, diag_);
    if (W && N && fr[u + pw - 1]) relax(u + pw - 1, dd, diag_);
    if (E && S && fr[u - pw + 1]) relax(u - pw + 1, dd, diag_);
    if (W && S && fr[u - pw - 1]) relax(u - pw - 1, dd, diag_);
  }
  if (max_key < kUnreachable)
    for (float& d : out) d = d > max_key ? max_key : d;  // unsettled: >= max_key is all we know
  return settled;
}

}  // namespace sitenav
