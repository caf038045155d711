#pragma once
// Forming the cluster layout of one step (cluster_pairs.hpp) inside the caller's parallel
// region, for the pair loop (pair_forces_clusters.hpp) and the strain-rate pass
// (strain_rate_clusters.hpp): the rows' clusters counted by equal shares of the particles,
// their prefix sums, the arrays sized, the fields written slot by slot, the owners, and
// each owner's list on the static schedule the caller's pair loop then takes, so that a
// thread reads the lists it built. Within an epoch of the pair lists (PairListEpoch) the
// layout formed at its start is kept, and only the fields are written again.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/physics/cluster_pairs.hpp"

namespace liqsph {

// Before the parallel region: whether the layout is kept (cp.keep: formed for this epoch, by
// a team of the size the region will have, over as many particles), and otherwise room for
// every thread's list and every row's first cluster.
template <int D>
void prepare_cluster_layout(ClusterPairs<D>& cp, const CellGrid<D>& grid, const PairListEpoch<D>& epoch,
                            std::size_t particles) {
  const int max_threads = omp_get_max_threads();
  cp.keep =
      epoch.x && cp.formed_epoch == epoch.epoch && cp.formed_threads == max_threads && cp.slot_of.size() == particles;
  if (cp.keep) return;
  if (cp.lists.size() < static_cast<std::size_t>(max_threads)) cp.lists.resize(max_threads);
  cp.row_first.resize(cp.rows(grid) + 1);
}

// Called by every thread of the region (orphaned worksharing: its barriers and singles bind
// to the caller's region). sized(total) runs once, on one thread, with the clusters counted
// and the arrays sized, before any write; where the layout is kept (cp.keep) the caller
// calls sized(cp.clusters()) itself before the region, which saves a single's barrier on
// most steps (each costs tens of microseconds with OMP_WAIT_POLICY=passive, issue 15).
// write(slot, i) fills slot `slot` with particle i (ClusterPairs::kPad in the padding,
// written only when the layout is formed). Returns the
// owners' count; owner k's list is cp.lists[thread].entries[cp.begin[k], cp.end[k]) for the
// thread that takes k in an `omp for schedule(static)` over the owners. radius2 is the
// support's square; the lists reach the epoch's skin further.
template <int D, class Sized, class Write>
std::int64_t form_cluster_layout(ClusterPairs<D>& cp, const CellGrid<D>& step_grid, const ParticleSet<D>& P,
                                 double radius2, const PairListEpoch<D>& epoch, Sized&& sized, Write&& write) {
  if (cp.keep) {  // the epoch's clusters and lists, with this step's fields (sized by the caller)
    const std::int64_t slots = static_cast<std::int64_t>(cp.slots());
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < slots; ++k)
      if (cp.particle_at[k] != ClusterPairs<D>::kPad) write(static_cast<std::size_t>(k), cp.particle_at[k]);
    return static_cast<std::int64_t>(cp.owners.size());
  }
  const int t = omp_get_thread_num(), threads = omp_get_num_threads();
  // formed from the epoch's first positions: the step's grid holds them where the epoch
  // starts now; a run resumed inside an epoch builds the grid they had
  const bool own = epoch.x && !epoch.fresh;
  const std::vector<Vec<D>>& X = epoch.x ? *epoch.x : P.x;
  if (own) {
#pragma omp single
    {
      cp.own_grid = step_grid;
      cp.own_grid.build(X, epoch.marks);
    }
  }
  const CellGrid<D>& grid = own ? cp.own_grid : step_grid;
  const std::int64_t rows = cp.rows(grid);
  std::uint32_t r0 = 0, r1 = 0;
  cp.row_block(grid, t, threads, r0, r1);
  for (std::uint32_t r = r0; r < r1; ++r) cp.row_first[r + 1] = cp.count_row(grid, r);
#pragma omp barrier
#pragma omp single
  {
    cp.row_first[0] = 0;
    for (std::int64_t r = 0; r < rows; ++r) cp.row_first[r + 1] += cp.row_first[r];
    const std::size_t total = cp.row_first[rows];
    cp.resize(total, P.size());
    sized(total);
  }
  for (std::uint32_t r = r0; r < r1; ++r) cp.fill_row(grid, r, cp.row_first[r], P, X, write);
  const double skin = epoch.x ? epoch.skin : 0.0;
  const double list_radius2 = skin > 0 ? std::pow(std::sqrt(radius2) + skin, 2) : radius2;
#pragma omp barrier
#pragma omp single
  {
    cp.finish(grid);
    cp.reach_cells = skin > 0 ? CellGrid<D>::kSub + 1 : CellGrid<D>::kSub;
    cp.formed_epoch = epoch.x ? epoch.epoch : -1;
    cp.formed_threads = threads;
    ++cp.formed;
  }
  const std::int64_t n_owners = static_cast<std::int64_t>(cp.owners.size());
  auto& mine = cp.lists[t];
  auto& list = mine.entries;
  list.clear();
  std::uint32_t lo = std::numeric_limits<std::uint32_t>::max(), hi = 0;
#pragma omp for schedule(static) nowait
  for (std::int64_t k = 0; k < n_owners; ++k) {
    cp.list(static_cast<std::size_t>(k), grid, list_radius2, list);
    lo = std::min(lo, cp.owners[k]), hi = std::max(hi, cp.owners[k]);
  }
  for (const auto& e : list) lo = std::min(lo, e.cluster), hi = std::max(hi, e.cluster);
  mine.reach_lo = lo, mine.reach_hi = hi;
#pragma omp barrier
  return n_owners;
}

}  // namespace liqsph
