#pragma once
// Clusters of particles and the list of cluster pairs within reach: the layout of the
// vectorised pair loop (pair_forces_clusters.hpp), after the cluster pair lists of GROMACS
// (Pall & Hess 2013, Comput. Phys. Commun. 184:2641). A cluster is up to kLanes particles
// that follow one another in the grid's cell order, within one row of cells along x and
// spanning at most two cells; its particles take consecutive slots, padded to kLanes. The
// loop then takes one particle of a cluster against all the lanes of another, with no
// gather: the fields are copied into slot order once per step.
//
// Each pair of clusters within reach (their boxes closer than the support) is listed once,
// with the cluster that holds fluid and, where both do, the lower one: a cluster of walls
// only lists nothing, and pairs of wall particles are never computed.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/neighbours/cell_grid.hpp"
#include "core/particles/particle_set.hpp"
#include "core/physics/simd_lanes.hpp"

namespace liqsph {

// When the pair loops may keep their clusters and lists from one step to the next (Verlet
// 1967's skin, as GROMACS keeps its cluster pair lists: Pall & Hess 2013): the lists are
// formed with a reach of the support plus a skin, from the positions `x` of the epoch's
// first step, and kept while the epoch lasts, which the caller ends when some particle has
// moved half the skin since (two particles then close by at most the skin), when the slots
// are permuted, or when a step wraps one across a periodic side. The loops still test every
// pair against the support itself, so a kept list computes the same pairs, in the same
// order for the whole epoch. Default (x null): formed on every call, from the particles'
// own positions.
template <int D>
struct PairListEpoch {
  const std::vector<Vec<D>>* x = nullptr;  // the positions the epoch's lists are formed from
  const std::uint8_t* marks = nullptr;     // the grid's marks (the walls), by slot
  long epoch = 0;                          // changes when the lists must be formed again
  // whether the epoch starts at this evaluation, so that x is the particles' positions and
  // the step's grid was built from them; otherwise (a run resumed inside an epoch) the
  // layout is formed on a grid of its own built from x, to the same lists
  bool fresh = true;
  double skin = 0.0;  // m, at most half the support (block_ranges' reach kSub + 1)
};

template <int D>
struct ClusterPairs {
  static constexpr int W = simd::kLanes;
  static constexpr std::uint32_t kPad = std::numeric_limits<std::uint32_t>::max();

  struct Entry {
    std::uint32_t cluster;  // the other cluster, seen shifted by shifts[shift]
    std::uint32_t shift;
  };

  // per cluster
  std::vector<std::uint8_t> count, has_fluid, has_wall, near_wall;
  std::vector<std::array<int, D>> last_cell;  // cell of its last particle
  std::vector<int> first_x;                   // x cell of its first particle
  std::vector<Vec<D>> lo, hi;                 // its bounding box
  // slots: W per cluster
  std::vector<std::uint32_t> particle_at;  // kPad in the padding
  std::vector<std::uint32_t> slot_of;      // by particle
  std::vector<std::uint32_t> cluster_of_rank;
  std::vector<std::uint32_t> owners;     // the clusters that hold fluid, in order
  std::vector<std::uint32_t> row_first;  // first cluster of each row (forming)
  // the list of owners[k]: lists[thread].entries[begin[k], end[k]), built by the thread that
  // takes owners[k] in the pair loop (the same static schedule)
  std::vector<std::uint32_t> begin, end;
  struct alignas(64) ThreadList {  // a cache line apart: each thread appends to its own
    std::vector<Entry> entries;
    // The lowest and highest cluster its owners and entries name: the only clusters whose
    // partial sums the thread's pair loop writes, so that the sums' reduction skips the
    // other threads' zeros elsewhere (with 2 threads, all but a band of rows between them)
    std::uint32_t reach_lo = std::numeric_limits<std::uint32_t>::max(), reach_hi = 0;
    bool reaches(std::uint32_t cluster) const { return cluster >= reach_lo && cluster <= reach_hi; }
  };
  std::vector<ThreadList> lists;
  std::array<Vec<D>, 27> shifts{};  // by code sum_d (sign_d + 1) 3^d
  // Whether a cluster of walls only owns its pairs too: every pair of clusters is then
  // listed once, by the lower, walls with walls included (the strain-rate pass, where the
  // walls are targets: strain_rate_clusters.hpp). Otherwise (the pair loop) a pair with a
  // cluster of walls only is listed by the other, and two such clusters never.
  bool walls_own = false;
  // The epoch the layout was formed for (PairListEpoch), the team size that formed its
  // lists (each thread reads those it built), whether the next call keeps it
  // (prepare_cluster_layout), how many times it was formed, and the grid a resumed run forms
  // it on (cluster_layout.hpp).
  long formed_epoch = -1;
  int formed_threads = 0;
  bool keep = false;
  long formed = 0;
  int reach_cells = CellGrid<D>::kSub;  // block_ranges' reach of the lists
  CellGrid<D> own_grid;

  std::size_t clusters() const { return count.size(); }
  std::size_t slots() const { return W * count.size(); }

  // Whether the layout covers this grid: along a periodic x the block of a cluster's two
  // cells and their neighbours `reach` cells away must not wrap onto itself (cell_grid.hpp,
  // block_ranges).
  static bool fits(const CellGrid<D>& grid, int reach = CellGrid<D>::kSub) {
    return !grid.periodic(0) || grid.cells_along(0) >= 2 * reach + 3;
  }

  // Forming the clusters, from the grid's last build over P.x, row by row of cells along x
  // (rows are independent, so threads can take them): rows() rows; count_row(r) clusters
  // in row r; then, with the clusters of the rows before r counted, fill_row(r, first, ...)
  // forms them from the positions X (the grid's) and calls slot(s, i) for each of their
  // slots, i = kPad in the padding; last, finish() lists the owners.
  std::uint32_t rows(const CellGrid<D>& grid) const {
    return static_cast<std::uint32_t>(grid.cell_count() / static_cast<std::size_t>(grid.cells_along(0)));
  }
  // Thread t's rows [r0, r1) of `threads`, by equal shares of the particles (rows differ
  // widely: a dam break's upper rows hold walls only)
  void row_block(const CellGrid<D>& grid, int t, int threads, std::uint32_t& r0, std::uint32_t& r1) const {
    const std::uint32_t nx = static_cast<std::uint32_t>(grid.cells_along(0)), nr = rows(grid);
    auto first_row_from = [&](int u) {
      const std::uint64_t target =
          grid.cell_start(static_cast<std::uint32_t>(grid.cell_count())) * static_cast<std::uint64_t>(u) / threads;
      std::uint32_t lo = 0, hi = nr;  // the first row whose particles start at or past target
      while (lo < hi) {
        const std::uint32_t mid = (lo + hi) / 2;
        if (grid.cell_start(mid * nx) < target)
          lo = mid + 1;
        else
          hi = mid;
      }
      return lo;
    };
    r0 = t == 0 ? 0 : first_row_from(t);
    r1 = t + 1 == threads ? nr : first_row_from(t + 1);
  }
  std::uint32_t count_row(const CellGrid<D>& grid, std::uint32_t r) const {
    std::uint32_t clusters = 0;
    for_each_in_row(grid, r, [&](std::uint32_t, std::uint32_t, bool starts) { clusters += starts; });
    return clusters;
  }
  // Sizes the arrays for `total` clusters and `n` particles (before the rows are filled).
  void resize(std::size_t total, std::size_t n) {
    count.resize(total), has_fluid.resize(total), has_wall.resize(total), near_wall.resize(total);
    last_cell.resize(total), first_x.resize(total), lo.resize(total), hi.resize(total);
    particle_at.resize(W * total);
    slot_of.resize(n), cluster_of_rank.resize(n);
  }
  template <class Slot>
  void fill_row(const CellGrid<D>& grid, std::uint32_t r, std::uint32_t first, const ParticleSet<D>& P,
                const std::vector<Vec<D>>& X, Slot&& slot) {
    const std::uint32_t nx = static_cast<std::uint32_t>(grid.cells_along(0));
    std::uint32_t c = first - 1, last_x = 0;
    auto close = [&] {  // the padding and the cell of the last particle
      for (int l = count[c]; l < W; ++l) particle_at[W * c + l] = kPad, slot(W * c + l, kPad);
      last_cell[c] = grid.coordinates(r * nx + last_x);
    };
    const auto& sorted = grid.sorted();
    for_each_in_row(grid, r, [&](std::uint32_t k, std::uint32_t x, bool starts) {
      const std::uint32_t i = sorted[k];
      if (starts) {
        if (c != first - 1) close();
        ++c;
        count[c] = 0, has_fluid[c] = 0, has_wall[c] = 0, near_wall[c] = 0;
        first_x[c] = static_cast<int>(x);
        lo[c] = X[i], hi[c] = X[i];
      }
      const std::uint32_t s = static_cast<std::uint32_t>(W * c + count[c]);
      particle_at[s] = i, slot_of[i] = s, cluster_of_rank[k] = c;
      slot(s, i);
      ++count[c];
      (P.kind[i] == ParticleKind::Fluid ? has_fluid : has_wall)[c] = 1;
      lo[c] = lo[c].cwiseMin(X[i]), hi[c] = hi[c].cwiseMax(X[i]);
      last_x = x;
    });
    if (c != first - 1) close();
  }
  void finish(const CellGrid<D>& grid);

  // The list of owners[k], into `out` (the calling thread's entries): the clusters whose
  // boxes lie closer than sqrt(radius2), within reach_cells; sets its near_wall flag where
  // a cluster with a wall lies within that reach (a superset of the fluid particles with a
  // wall particle inside the support, which is what the crossing monitor needs).
  // (cluster_pairs.cpp)
  void list(std::size_t k, const CellGrid<D>& grid, double radius2, std::vector<Entry>& out);

 private:
  using V = Vec<D>;
  // f(rank, x cell, whether the particle starts a cluster) over row r's particles in order:
  // a cluster takes up to W particles of at most two neighbouring cells
  template <class F>
  static void for_each_in_row(const CellGrid<D>& grid, std::uint32_t r, F&& f) {
    const std::uint32_t nx = static_cast<std::uint32_t>(grid.cells_along(0)), row0 = r * nx;
    const std::uint32_t k0 = grid.cell_start(row0), k1 = grid.cell_start(row0 + nx);
    const auto& sorted = grid.sorted();
    int in_cluster = W;
    std::uint32_t x0 = 0;
    for (std::uint32_t k = k0; k < k1; ++k) {
      const std::uint32_t x = grid.cell_index(sorted[k]) - row0;
      const bool starts = in_cluster == W || x > x0 + 1;
      if (starts) in_cluster = 0, x0 = x;
      ++in_cluster;
      f(k, x, starts);
    }
  }
  static std::uint32_t shift_code(const V& s) {
    std::uint32_t code = 0, place = 1;
    for (int d = 0; d < D; ++d, place *= 3) code += place * static_cast<std::uint32_t>(s[d] < 0 ? 0 : s[d] > 0 ? 2 : 1);
    return code;
  }
};

// What a cluster scratch holds for n particles on `threads` threads once it has run: the
// slots per particle (the padding of clusters cut short by a row's end or a third cell;
// measured on the shipped cases' grids, 1.06 to 1.16 in 2D and 1.61 in 3D, where the rows are
// sparser, so 1.25 and 1.65 here), each with `fields` fields and `sums` partial sums per
// thread (with their 25 % margin), all doubles, and per cluster its box and about 12 list
// entries.
template <int D>
std::size_t cluster_scratch_bytes(std::size_t n, std::size_t threads, int fields, int sums) {
  const double padding = D == 2 ? 1.25 : 1.65;
  const double slots = padding * static_cast<double>(n), clusters = slots / ClusterPairs<D>::W;
  const double per_slot = 8.0 * (fields + 1.25 * static_cast<double>(threads) * sums) + 4.0;
  const double per_cluster = 4 + 4 * (D + 1) + 16 * D + 12 + 12 * sizeof(typename ClusterPairs<D>::Entry);
  return static_cast<std::size_t>(slots * per_slot + clusters * per_cluster + 8.0 * static_cast<double>(n));
}

// What the cluster pair loop keeps between steps, so that it does not allocate: the layout,
// the fields copied into slot order, and each thread's partial sums in slot order (zero
// between calls: the loop clears what it reads).
template <int D>
struct ClusterScratch {
  // fields, each W lanes; a loop without the Morris term uses the first kInviscidFields
  enum Field : int {
    kX = 0,
    kV = D,
    kRho = 2 * D,
    kPr2,
    kMass,
    kSound,
    kVolume,
    kSlope,
    kFluid,
    kInviscidFields,
    kMu = kInviscidFields,
    kVisc,
    kNormal = kVisc + D,
    kDepth = kNormal + D,  // Morris, no-slip
    kFields
  };
  // partial sums: acceleration, density rate, density diffusion, XSPH (a loop without XSPH
  // keeps the first kSumsWithoutXsph)
  enum Sum : int { kA = 0, kDrho = D, kDiff, kSumsWithoutXsph, kXs = kSumsWithoutXsph, kSums = kXs + D };
  // cluster_scratch_bytes for the loop's terms: a loop without the Morris term keeps
  // kInviscidFields, one without XSPH kSumsWithoutXsph.
  static std::size_t estimated_bytes(std::size_t n, std::size_t threads, bool morris, bool xsph) {
    return cluster_scratch_bytes<D>(n, threads, morris ? kFields : kInviscidFields, xsph ? kSums : kSumsWithoutXsph);
  }
  ClusterPairs<D> pairs;
  // Both cluster by cluster, each field's (or sum's) W lanes side by side: a cluster's data
  // are one block, loaded whole by the pair loop.
  std::vector<double> fields;
  std::vector<std::vector<double>> partial;
  std::size_t partial_slots = 0;  // slots the partials hold, rounded up
  int partial_sums = 0;           // sums per slot they hold
};

}  // namespace liqsph
