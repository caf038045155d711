#pragma once
// Cell-linked list over a fixed box (the case's domain), rebuilt every step by a counting
// sort. Cells are half a kernel support wide (kSub = 2 cells per support), so the
// neighbours of a point lie in the 5^D block of cells around its own: 5 x 5 x 1.65 dx rows
// hold ~30 % fewer candidates than 3 x 3 cells of a full support, for the same number of
// contiguous runs per row. Along a periodic axis the cells wrap, and the
// image shift (+-L) is applied per visited cell, not per pair: a non-periodic case pays
// nothing for the feature, and a periodic one no branch in the pair loop.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/parallel_loops.hpp"
#include "core/vec.hpp"

namespace liqsph {

template <int D>
class CellGrid {
 public:
  using V = Vec<D>;

  static constexpr int kSub = 2;  // cells per search radius

  // `radius` is the search radius (the kernel support). Throws std::invalid_argument when a
  // periodic axis is shorter than 2.5 radii (the block of cells would then wrap onto itself
  // and see a neighbour twice).
  void configure(const V& lo, const V& hi, double radius, std::array<bool, 3> periodic) {
    lo_ = lo;
    length_ = hi - lo;
    std::size_t total = 1;
    for (int d = 0; d < D; ++d) {
      periodic_[d] = periodic[d];
      // Cells are dense over the box: counted as doubles first, so a huge box over a tiny
      // radius is refused (the api refuses it before, see estimate_grid_cells) rather than
      // wrapped around in an int.
      const double along = std::floor(length_[d] * kSub / radius);
      if (!(along * static_cast<double>(total) <= 2147483647.0))
        throw std::length_error("the neighbour grid would need more than 2^31 cells: the domain is too large for the spacing");
      n_[d] = std::max(1, static_cast<int>(along));
      if (periodic_[d] && n_[d] < 2 * kSub + 1)
        throw std::invalid_argument("periodic axis " + std::to_string(d) +
                                    " is shorter than 2.5 kernel supports");
      inv_cell_[d] = n_[d] / length_[d];
      stride_[d] = static_cast<int>(total);
      total *= static_cast<std::size_t>(n_[d]);
    }
    cell_start_.assign(total + 1, 0);
  }

  std::size_t cell_count() const { return cell_start_.size() - 1; }
  int cells_along(int d) const { return n_[d]; }

  // Cell coordinates of a point; points outside the box are clamped into the border cells
  // (the stability monitor reports them as having left the domain).
  std::array<int, D> cell_of(const V& x) const {
    std::array<int, D> c{};
    for (int d = 0; d < D; ++d) {
      int k = static_cast<int>(std::floor((x[d] - lo_[d]) * inv_cell_[d]));
      c[d] = k < 0 ? 0 : (k >= n_[d] ? n_[d] - 1 : k);
    }
    return c;
  }
  std::uint32_t linear(const std::array<int, D>& c) const {
    std::uint32_t k = 0;
    for (int d = 0; d < D; ++d) k += static_cast<std::uint32_t>(c[d] * stride_[d]);
    return k;
  }

  // `marked` (optional, one 0/1 byte per particle, e.g. the particle kinds with walls 1):
  // marked_before()[k] then counts the marked particles among the first k of sorted().
  void build(const std::vector<V>& x, const std::uint8_t* marked = nullptr) {
    const std::size_t n = x.size();
    cell_id_.resize(n);
    sorted_.resize(n);
    rank_.resize(n);
    const std::int64_t count = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static) if (count >= kLightLoopMinParallel)
    for (std::int64_t i = 0; i < count; ++i) cell_id_[i] = linear(cell_of(x[i]));
    // Counting sort: the counts, their running sum (each cell's end), then the particles
    // placed from the last, each end stepping back to its cell's start. That leaves every
    // cell's particles in increasing index, as a forward pass with a copy of the starts
    // would, one pass over the cells fewer.
    std::fill(cell_start_.begin(), cell_start_.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_id_[i]];
    const std::size_t cells = cell_start_.size() - 1;
    for (std::size_t c = 1; c < cells; ++c) cell_start_[c] += cell_start_[c - 1];
    cell_start_[cells] = static_cast<std::uint32_t>(n);
    for (std::size_t i = n; i-- > 0;) {
      const std::uint32_t k = --cell_start_[cell_id_[i]];
      sorted_[k] = static_cast<std::uint32_t>(i);
      rank_[i] = k;
    }
    if (!marked) {
      marked_before_.clear();
      return;
    }
    marked_before_.resize(n + 1);
    marked_before_[0] = 0;
    for (std::size_t k = 0; k < n; ++k) marked_before_[k + 1] = marked_before_[k] + (marked[sorted_[k]] != 0);
  }
  const std::vector<std::uint32_t>& marked_before() const { return marked_before_; }
  // Whether sorted()[begin, end) may hold a marked (wall) particle, or may hold an unmarked
  // one: loops that need only one kind skip a run the grid knows holds none of it. Without
  // marks every run may hold both.
  bool may_hold_marked(std::uint32_t begin, std::uint32_t end) const {
    return marked_before_.empty() || marked_before_[end] != marked_before_[begin];
  }
  bool may_hold_unmarked(std::uint32_t begin, std::uint32_t end) const {
    return marked_before_.empty() || marked_before_[end] - marked_before_[begin] != end - begin;
  }

  // The cell (linear index) particle i was sorted into by the last build.
  std::uint32_t cell_index(std::uint32_t i) const { return cell_id_[i]; }
  // The first place in sorted() of a cell's particles; cell_start(cell_count()) is the size.
  std::uint32_t cell_start(std::uint32_t cell) const { return cell_start_[cell]; }
  bool periodic(int d) const { return periodic_[d]; }
  const V& lower() const { return lo_; }  // the box's lower corner
  const V& lengths() const { return length_; }
  // A cell's coordinates from its linear index.
  std::array<int, D> coordinates(std::uint32_t cell) const {
    std::array<int, D> c{};
    for (int d = D - 1; d >= 0; --d) c[d] = static_cast<int>(cell / static_cast<std::uint32_t>(stride_[d])), cell -= static_cast<std::uint32_t>(c[d] * stride_[d]);
    return c;
  }

  // Particle indices in cell order: the permutation that reorders storage by cell.
  const std::vector<std::uint32_t>& sorted() const { return sorted_; }
  // The inverse: rank()[i] is particle i's place in sorted(). The symmetric pair loop takes
  // a pair from the particle of lower rank.
  const std::vector<std::uint32_t>& rank() const { return rank_; }

  // A contiguous run [begin, end) of sorted() whose particles are seen shifted by `shift`.
  struct Range {
    std::uint32_t begin, end;
    V shift;
  };
  // rows of the (2 reach + 1)^D block of cells, up to 3 runs each (the row, and its wrapped
  // ends); kMaxRanges for the block of one support, kMaxListRanges for the wider block of a
  // pair list with a skin (block_ranges' reach kSub + 1, core/physics/cluster_pairs.hpp)
  static constexpr int max_ranges(int reach) {
    return 3 * (D == 2 ? 2 * reach + 1 : (2 * reach + 1) * (2 * reach + 1));
  }
  static constexpr int kMaxRanges = max_ranges(kSub);
  static constexpr int kMaxListRanges = max_ranges(kSub + 1);

  // The runs of sorted() that hold the candidate neighbours of xi, for hot loops that want
  // plain indices rather than a callback. Returns the number of ranges written.
  int neighbour_ranges(const V& xi, Range* out) const {
    const auto ci = cell_of(xi);
    return block_ranges(ci, ci[0], out);
  }

  // The same for a run of cells along x: the cells (x0 .. ci[0], ci[1..]) and their
  // neighbours `reach` cells away, i.e. the candidates of every point in that run (the
  // cluster pair list, core/physics/cluster_pairs.hpp), within kSub cells of one support or
  // kSub + 1 of a support and a skin of up to half of it. x0 <= ci[0], and the run plus
  // 2 reach cells must fit in the row along a periodic x (cells_along(0) >= ci[0] - x0 +
  // 2 reach + 1), or a cell would be listed twice; `out` holds max_ranges(reach). Along a
  // periodic y or z, reach kSub + 1 wraps once, onto rows with another shift, since
  // configure() leaves at least 2 kSub + 1 cells there.
  int block_ranges(const std::array<int, D>& ci, int x0, Range* out, int reach = kSub) const {
    int count = 0;
    std::array<int, D> off{};
    for (int d = 1; d < D; ++d) off[d] = -reach;
    const int x_lo = std::max(x0 - reach, 0), x_hi = std::min(ci[0] + reach, n_[0] - 1);
    const int below = periodic_[0] ? std::max(0, reach - x0) : 0;                   // wrapped cells
    const int above = periodic_[0] ? std::max(0, ci[0] + reach - (n_[0] - 1)) : 0;  // at each end
    while (true) {
      std::array<int, D> c{};
      V shift = V::Zero();
      bool inside = true;
      for (int d = 1; d < D; ++d) {
        int k = ci[d] + off[d];
        if (k < 0 || k >= n_[d]) {
          if (!periodic_[d]) { inside = false; break; }
          shift[d] = k < 0 ? -length_[d] : length_[d];
          k = k < 0 ? k + n_[d] : k - n_[d];
        }
        c[d] = k;
      }
      if (inside) {
        c[0] = x_lo;
        const std::uint32_t row = linear(c);
        out[count++] = {cell_start_[row], cell_start_[row + static_cast<std::uint32_t>(x_hi - x_lo) + 1], shift};
        const std::uint32_t row0 = row - static_cast<std::uint32_t>(x_lo);  // cell x = 0
        if (below > 0) {  // cells n-below .. n-1, seen one period to the left
          V s = shift;
          s[0] = -length_[0];
          out[count++] = {cell_start_[row0 + static_cast<std::uint32_t>(n_[0] - below)],
                          cell_start_[row0 + static_cast<std::uint32_t>(n_[0])], s};
        }
        if (above > 0) {  // cells 0 .. above-1, seen one period to the right
          V s = shift;
          s[0] = length_[0];
          out[count++] = {cell_start_[row0], cell_start_[row0 + static_cast<std::uint32_t>(above)], s};
        }
      }
      int d = 1;
      while (d < D && ++off[d] > reach) off[d++] = -reach;
      if (d >= D) break;
    }
    return count;
  }

  // Calls f(j, x_ij, r2) for every particle j with |x_i - x_j|^2 < radius2 (self included),
  // where x_ij = x_i - x_j is the minimum-image separation. The cells of one row along x
  // are consecutive in the sorted order, so each row of the 3^D block is one contiguous
  // run of particles (plus one wrapped cell at a periodic x boundary).
  template <class F>
  void for_each_neighbour(const V& xi, double radius2, const std::vector<V>& x, F&& f) const {
    Range ranges[kMaxRanges];
    const int n = neighbour_ranges(xi, ranges);
    for (int r = 0; r < n; ++r) {
      const V origin = xi - ranges[r].shift;
      for (std::uint32_t k = ranges[r].begin; k < ranges[r].end; ++k) {
        const std::uint32_t j = sorted_[k];
        const V xij = origin - x[j];
        const double r2 = xij.squaredNorm();
        if (r2 < radius2) f(j, xij, r2);
      }
    }
  }

 private:
  V lo_ = V::Zero(), length_ = V::Ones(), inv_cell_ = V::Ones();
  std::array<int, D> n_{}, stride_{};
  std::array<bool, D> periodic_{};
  std::vector<std::uint32_t> cell_start_, cell_id_, sorted_, rank_, marked_before_;
};

}  // namespace liqsph
