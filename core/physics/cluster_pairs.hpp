#pragma once
// Clusters of particles and the list of cluster pairs within reach: the layout of the
// vectorised pair loop (pair_forces_clusters.hpp), after the cluster pair lists of GROMACS
// (Pall & Hess 2013, Comput. Phys. Commun. 184:2641). A cluster is up to kLanes particles
// that follow one another along x in a strip of the box (ClusterPairs::form), about as wide
// as it is tall; its particles take consecutive slots, padded to kLanes. The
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
  // the positions the epoch's lists are formed from: the particles' own where the epoch
  // starts, the saved ones in a run resumed inside an epoch (the same lists, the same bits)
  const std::vector<Vec<D>>* x = nullptr;
  long epoch = 0;     // changes when the lists must be formed again
  double skin = 0.0;  // m, at most half the support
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
  std::vector<Vec<D>> lo, hi;  // its bounding box
  // slots: W per cluster
  std::vector<std::uint32_t> particle_at;  // kPad in the padding
  std::vector<std::uint32_t> slot_of;      // by particle
  std::vector<std::uint32_t> owners;       // the clusters that hold fluid, in order
  // the list of owners[k]: lists[thread].entries[begin[k], end[k]), built by the thread that
  // takes owners[k] in the pair loop (the same static schedule)
  std::vector<std::uint32_t> begin, end;
  struct alignas(64) ThreadList {  // a cache line apart: each thread appends to its own
    std::vector<Entry> entries;
    // The lowest and highest cluster its owners and entries name: the only clusters whose
    // partial sums the thread's pair loop writes, so that the sums' reduction skips the
    // other threads' zeros elsewhere (with 2 threads, all but a band of strips between them)
    std::uint32_t reach_lo = std::numeric_limits<std::uint32_t>::max(), reach_hi = 0;
    bool reaches(std::uint32_t cluster) const { return cluster >= reach_lo && cluster <= reach_hi; }
  };
  std::vector<ThreadList> lists;
  std::array<Vec<D>, 27> shifts{};  // by code sum_d (image_d + 1) 3^d, image_d in {-1, 0, 1}
  // Whether a cluster of walls only owns its pairs too: every pair of clusters is then
  // listed once, by the lower, walls with walls included (the strain-rate pass, where the
  // walls are targets: strain_rate_clusters.hpp). Otherwise (the pair loop) a pair with a
  // cluster of walls only is listed by the other, and two such clusters never.
  bool walls_own = false;
  // The epoch the layout was formed for (PairListEpoch), the team size that formed its
  // lists (each thread reads those it built), whether the next call keeps it
  // (prepare_cluster_layout) and how many times it was formed (cluster_layout.hpp).
  long formed_epoch = -1;
  int formed_threads = 0;
  bool keep = false;
  long formed = 0;

  // The strips the clusters are cut from (GROMACS's columns, Pall & Hess 2013 §4, laid along
  // x here, so that the clusters follow the grid's row-major storage order): the box is cut
  // across y (and z) into strips of width strip_width[d]; a strip's particles are sorted along
  // x and cut into clusters of W, each spanning at most `width` along x. With width the side
  // of a square (cube) holding W particles at the fluid's spacing, a cluster is a 2 x 2 block
  // in 2D (1.6 dp on a side in 3D), not the 4 x 1 strip of cells of a grid row, and lists
  // fewer cluster pairs per particle within a support.
  double width = 0.0;                      // m, the clusters' largest extent along x
  Vec<D> origin = Vec<D>::Zero();          // the grid's box
  Vec<D> period = Vec<D>::Zero();          // its lengths, where periodic; 0 elsewhere
  Vec<D> strip_width = Vec<D>::Ones();     // by axis (axis 0 unused)
  std::array<int, D> strips_along{};       // by axis (axis 0: 1)
  std::vector<std::uint32_t> strip_start;  // first place in `order` of each strip's particles
  std::vector<std::uint32_t> strip_first;  // first cluster of each strip
  std::vector<std::uint32_t> order;        // the particles, strip by strip, each along x

  std::size_t clusters() const { return count.size(); }
  std::size_t slots() const { return W * count.size(); }
  std::size_t strips() const { return strip_first.empty() ? 0 : strip_first.size() - 1; }

  // Whether the layout covers this grid: along a periodic x the block of cells `reach` cells
  // around a cluster must not wrap onto itself. The strips need no more than the grid's own
  // 2.5 supports along a periodic axis (a pair is then seen under one image only); the
  // condition is the one the skin's setup and the estimates were written against, kept so
  // that short periodic boxes take the path they took.
  static bool fits(const CellGrid<D>& grid, int reach = CellGrid<D>::kSub) {
    return !grid.periodic(0) || grid.cells_along(0) >= 2 * reach + 3;
  }

  // Forms the clusters from the positions X (the particles' P, or the epoch's first ones),
  // called by every thread of a parallel region (orphaned worksharing, cluster_pairs.cpp):
  // the strips, their particles sorted along x, the clusters counted, the arrays sized, the
  // clusters filled (count, flags, box, particle_at, slot_of) and the owners listed. Ends
  // with the team's barrier. `radius` is the support: the strips are never wider.
  void form(const CellGrid<D>& grid, const ParticleSet<D>& P, const std::vector<Vec<D>>& X, double radius);

  // The list of owners[k], into `out` (the calling thread's entries): the clusters whose
  // boxes lie closer than sqrt(radius2), under each periodic image; sets its near_wall flag
  // where a cluster with a wall lies within that reach (a superset of the fluid particles
  // with a wall particle inside the support, which is what the crossing monitor needs).
  // (cluster_pairs.cpp)
  void list(std::size_t k, double radius2, std::vector<Entry>& out);

 private:
  using V = Vec<D>;
  void configure_strips(const CellGrid<D>& grid, const ParticleSet<D>& P, double radius);
  std::uint32_t strip_of(const V& x) const;
  std::uint32_t cut_strip(std::uint32_t s, const std::vector<V>& X, bool fill, std::uint32_t first,
                          const ParticleSet<D>& P);
};

// What a cluster scratch holds for n particles on `threads` threads once it has run: the
// slots per particle (the padding of clusters cut short by a strip's end or a gap along x;
// measured on the shipped cases after 5 steps, 1.00 to 1.10 in 2D and 1.12 in the 3D tank,
// so 1.15 and 1.2 here), each with `fields` fields and `sums` partial sums per thread (with
// their 25 % margin), all doubles; per cluster its count and flags, its box, its owner's
// place in the lists and about 12 list entries (measured 3.3 to 5.0 without a skin); per
// particle its place in the strips' order and its slot.
template <int D>
std::size_t cluster_scratch_bytes(std::size_t n, std::size_t threads, int fields, int sums) {
  const double padding = D == 2 ? 1.15 : 1.2;
  const double slots = padding * static_cast<double>(n), clusters = slots / ClusterPairs<D>::W;
  const double per_slot = 8.0 * (fields + 1.25 * static_cast<double>(threads) * sums) + 4.0;
  const double per_cluster = 4 + 16 * D + 12 + 12 * sizeof(typename ClusterPairs<D>::Entry);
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
