// Pair-loop instantiations for the Quintic kernel (see pair_forces_table.hpp).
#include "core/physics/pair_forces_table.hpp"

namespace liqsph::detail {

template <int D>
PairForcesFn<D> quintic_pair_forces(unsigned mask) {
  return pair_table<D, kernels::Quintic<D>>(mask);
}
template PairForcesFn<2> quintic_pair_forces<2>(unsigned);
template PairForcesFn<3> quintic_pair_forces<3>(unsigned);

}  // namespace liqsph::detail
