// ClusterPairs' owners and lists (cluster_pairs.hpp), compiled once for 2 and 3 dimensions.
#include "core/physics/cluster_pairs.hpp"

#include <algorithm>

namespace liqsph {

template <int D>
void ClusterPairs<D>::finish(const CellGrid<D>& grid) {
  owners.clear();
  for (std::size_t c = 0; c < count.size(); ++c)
    if (has_fluid[c] || walls_own) owners.push_back(static_cast<std::uint32_t>(c));
  begin.resize(owners.size());
  end.resize(owners.size());
  const V L = grid.lengths();
  for (int code = 0; code < 27; ++code) {
    int rest = code;
    for (int d = 0; d < D; ++d, rest /= 3) shifts[code][d] = (rest % 3 - 1) * L[d];
  }
}

// A branch-free form (every candidate written, the end moved past those within reach) and a
// form with the boxes' gaps in SIMD lanes gave the same lists and measured no faster (14 to
// 15 % of a dam break's run on 1 thread, as this one): the cost is spread over the ranges'
// lookups and the candidates, about 25 per cluster.
template <int D>
void ClusterPairs<D>::list(std::size_t k, const CellGrid<D>& grid, double radius2, std::vector<Entry>& out) {
  const std::uint32_t a = owners[k];
  begin[k] = static_cast<std::uint32_t>(out.size());
  typename CellGrid<D>::Range ranges[CellGrid<D>::kMaxListRanges];
  const int nr = grid.block_ranges(last_cell[a], first_x[a], ranges, reach_cells);
  bool near = has_wall[a] != 0;
  for (int rr = 0; rr < nr; ++rr) {
    if (ranges[rr].begin == ranges[rr].end) continue;
    const V& s = ranges[rr].shift;
    const std::uint32_t code = shift_code(s);
    const std::uint32_t b0 = cluster_of_rank[ranges[rr].begin], b1 = cluster_of_rank[ranges[rr].end - 1];
    // a run before a's clusters lends a only its walls (for near_wall): none there, nothing
    // to take; where walls own their pairs, the lower cluster of each pair is never a
    if (b1 < a && (walls_own || !grid.may_hold_marked(ranges[rr].begin, ranges[rr].end))) continue;
    for (std::uint32_t b = b0; b <= b1; ++b) {
      // each pair of fluid clusters once, by the lower; a pair with walls by the fluid one
      const bool owned = b >= a || (!has_fluid[b] && !walls_own);
      if (!owned && !(has_wall[b] && !near)) continue;  // nothing to list, nothing to learn
      if (b != a) {
        double g2 = 0;  // between the boxes of a and of b seen shifted by s
        for (int d = 0; d < D; ++d) {
          const double g = std::max({0.0, lo[a][d] - (hi[b][d] + s[d]), (lo[b][d] + s[d]) - hi[a][d]});
          g2 += g * g;
        }
        if (g2 >= radius2) continue;
      }
      near |= has_wall[b] != 0;
      if (owned) out.push_back({b, code});
    }
  }
  near_wall[a] = near;
  end[k] = static_cast<std::uint32_t>(out.size());
}

template struct ClusterPairs<2>;
template struct ClusterPairs<3>;

}  // namespace liqsph
