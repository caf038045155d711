#pragma once
// Builds the table of pair-loop instantiations for one kernel: entry m is the loop compiled
// with term mask m (nullptr for masks that combine two viscosity forms). Included only by
// the per-kernel translation units, which spread the compile time over several files.
#include <utility>

#include "core/kernels/kernels.hpp"
#include "core/physics/pair_forces_clusters.hpp"
#include "core/physics/pair_terms.hpp"

namespace liqsph::detail {

template <int D, class K, unsigned M>
constexpr PairForcesFn<D> pair_entry() {
  if constexpr (cluster_loop_covers<K>(M)) return &cluster_pair_forces<D, K, M>;
  else if constexpr (valid_pair_mask(M)) return &pair_forces<D, K, M>;
  else return nullptr;
}

template <int D, class K, std::size_t... M>
PairForcesFn<D> pair_lookup(unsigned mask, std::index_sequence<M...>) {
  static constexpr PairForcesFn<D> table[] = {pair_entry<D, K, static_cast<unsigned>(M)>()...};
  return mask < sizeof...(M) ? table[mask] : nullptr;
}

template <int D, class K>
PairForcesFn<D> pair_table(unsigned mask) {
  return pair_lookup<D, K>(mask, std::make_index_sequence<kPairTermMaskCount>{});
}

// One definition per kernel file (pair_forces_<kernel>.cpp).
template <int D> PairForcesFn<D> quintic_pair_forces(unsigned mask);
template <int D> PairForcesFn<D> cubic_pair_forces(unsigned mask);
template <int D> PairForcesFn<D> wendland_pair_forces(unsigned mask);
template <int D> PairForcesFn<D> gaussian_pair_forces(unsigned mask);

}  // namespace liqsph::detail
