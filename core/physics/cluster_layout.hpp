#pragma once
// Forming the cluster layout of one step (cluster_pairs.hpp) inside the caller's parallel
// region, for the pair loop (pair_forces_clusters.hpp) and the strain-rate pass
// (strain_rate_clusters.hpp): the clusters cut from the strips (ClusterPairs::form), the
// arrays sized, the fields written slot by slot, and each owner's list on the static
// schedule the caller's pair loop then takes, so that a thread reads the lists it built.
// Within an epoch of the pair lists (PairListEpoch) the layout formed at its start is kept,
// and only the fields are written again.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/physics/cluster_pairs.hpp"

namespace liqsph {

// Before the parallel region: whether the layout is kept (cp.keep: formed for this epoch, by
// a team of the size the region will have, over as many particles), and otherwise room for
// every thread's list.
template <int D>
void prepare_cluster_layout(ClusterPairs<D>& cp, const PairListEpoch<D>& epoch, std::size_t particles) {
  const int max_threads = omp_get_max_threads();
  cp.keep =
      epoch.x && cp.formed_epoch == epoch.epoch && cp.formed_threads == max_threads && cp.slot_of.size() == particles;
  if (cp.keep) return;
  if (cp.lists.size() < static_cast<std::size_t>(max_threads)) cp.lists.resize(max_threads);
}

// Called by every thread of the region (orphaned worksharing: its barriers and singles bind
// to the caller's region). sized(total) runs once, on one thread, with the clusters formed
// and the arrays sized, before any write; where the layout is kept (cp.keep) the caller
// calls sized(cp.clusters()) itself before the region, which saves a single's barrier on
// most steps (each costs tens of microseconds with OMP_WAIT_POLICY=passive, issue 15).
// write(slot, i) fills slot `slot` with particle i (ClusterPairs::kPad in the padding).
// Returns the owners' count; owner k's list is cp.lists[thread].entries[cp.begin[k], cp.end[k])
// for the thread that takes k in an `omp for schedule(static)` over the owners. radius2 is
// the support's square; the lists reach the epoch's skin further.
template <int D, class Sized, class Write>
std::int64_t form_cluster_layout(ClusterPairs<D>& cp, const CellGrid<D>& grid, const ParticleSet<D>& P, double radius2,
                                 const PairListEpoch<D>& epoch, Sized&& sized, Write&& write) {
  const std::int64_t slots_before = cp.keep ? static_cast<std::int64_t>(cp.slots()) : 0;
  // the padding is written when the layout is formed, and left as it is while it is kept
  auto write_slots = [&](std::int64_t slots, bool padding) {
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < slots; ++k)
      if (padding || cp.particle_at[k] != ClusterPairs<D>::kPad) write(static_cast<std::size_t>(k), cp.particle_at[k]);
  };
  if (cp.keep) {  // the epoch's clusters and lists, with this step's fields (sized by the caller)
    write_slots(slots_before, false);
    return static_cast<std::int64_t>(cp.owners.size());
  }
  const int t = omp_get_thread_num(), threads = omp_get_num_threads();
  // formed from the epoch's first positions (the particles' own where the epoch starts now,
  // or a run resumed inside an epoch)
  const std::vector<Vec<D>>& X = epoch.x ? *epoch.x : P.x;
  cp.form(grid, P, X, std::sqrt(radius2));
#pragma omp single
  {
    sized(cp.clusters());
    cp.formed_epoch = epoch.x ? epoch.epoch : -1;
    cp.formed_threads = threads;
    ++cp.formed;
  }
  write_slots(static_cast<std::int64_t>(cp.slots()), true);
  const double skin = epoch.x ? epoch.skin : 0.0;
  const double list_radius2 = skin > 0 ? std::pow(std::sqrt(radius2) + skin, 2) : radius2;
  const std::int64_t n_owners = static_cast<std::int64_t>(cp.owners.size());
  auto& mine = cp.lists[t];
  auto& list = mine.entries;
  list.clear();
  std::uint32_t lo = std::numeric_limits<std::uint32_t>::max(), hi = 0;
#pragma omp for schedule(static) nowait
  for (std::int64_t k = 0; k < n_owners; ++k) {
    cp.list(static_cast<std::size_t>(k), list_radius2, list);
    lo = std::min(lo, cp.owners[k]), hi = std::max(hi, cp.owners[k]);
  }
  for (const auto& e : list) lo = std::min(lo, e.cluster), hi = std::max(hi, e.cluster);
  mine.reach_lo = lo, mine.reach_hi = hi;
#pragma omp barrier
  return n_owners;
}

}  // namespace liqsph
