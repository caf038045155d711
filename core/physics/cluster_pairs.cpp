// ClusterPairs' owners and lists (cluster_pairs.hpp), compiled once for 2 and 3 dimensions.
#include "core/physics/cluster_pairs.hpp"

#include <algorithm>

namespace liqsph {

template <int D>
void ClusterPairs<D>::finish(const CellGrid<D>& grid) {
  owners.clear();
  for (std::size_t c = 0; c < count.size(); ++c)
    if (has_fluid[c]) owners.push_back(static_cast<std::uint32_t>(c));
  begin.resize(owners.size());
  end.resize(owners.size());
  const V L = grid.lengths();
  for (int code = 0; code < 27; ++code) {
    int rest = code;
    for (int d = 0; d < D; ++d, rest /= 3) shifts[code][d] = (rest % 3 - 1) * L[d];
  }
}

// Without branches on the distances: every candidate is written, and the end moves on past
// those within reach (about half of them, which a branch would mispredict).
template <int D>
void ClusterPairs<D>::list(std::size_t k, const CellGrid<D>& grid, double radius2, std::vector<Entry>& out) {
  const std::uint32_t a = owners[k];
  typename CellGrid<D>::Range ranges[CellGrid<D>::kMaxRanges];
  const int nr = grid.block_ranges(last_cell[a], first_x[a], ranges);
  std::uint32_t b0[CellGrid<D>::kMaxRanges], b1[CellGrid<D>::kMaxRanges];
  std::size_t candidates = 0;
  for (int rr = 0; rr < nr; ++rr) {
    b0[rr] = 1, b1[rr] = 0;  // empty
    if (ranges[rr].begin == ranges[rr].end) continue;
    const std::uint32_t first = cluster_of_rank[ranges[rr].begin], last = cluster_of_rank[ranges[rr].end - 1];
    // a run before a's clusters lends a only its walls (for near_wall): none there, nothing to take
    if (last < a && !grid.may_hold_marked(ranges[rr].begin, ranges[rr].end)) continue;
    b0[rr] = first, b1[rr] = last;
    candidates += last - first + 1;
  }
  const std::size_t base = out.size();
  out.resize(base + candidates);
  Entry* w = out.data() + base;
  bool near = has_wall[a] != 0;
  for (int rr = 0; rr < nr; ++rr) {
    const V& s = ranges[rr].shift;
    const std::uint32_t code = shift_code(s);
    for (std::uint32_t b = b0[rr]; b <= b1[rr]; ++b) {
      double g2 = 0;  // between the boxes of a and of b seen shifted by s
      for (int d = 0; d < D; ++d) {
        const double g = std::max(std::max(0.0, lo[a][d] - (hi[b][d] + s[d])), (lo[b][d] + s[d]) - hi[a][d]);
        g2 += g * g;
      }
      // bitwise, not || and &&, which the compiler makes branches of
      const unsigned reach = static_cast<unsigned>(g2 < radius2) | static_cast<unsigned>(b == a);
      // each pair of fluid clusters once, by the lower; a pair with walls by the fluid one
      const unsigned owned = static_cast<unsigned>(b >= a) | static_cast<unsigned>(has_fluid[b] == 0);
      near |= (reach & has_wall[b]) != 0;
      *w = {b, code};
      w += reach & owned;
    }
  }
  out.resize(static_cast<std::size_t>(w - out.data()));
  begin[k] = static_cast<std::uint32_t>(base);
  end[k] = static_cast<std::uint32_t>(out.size());
  near_wall[a] = near;
}

template struct ClusterPairs<2>;
template struct ClusterPairs<3>;

}  // namespace liqsph
