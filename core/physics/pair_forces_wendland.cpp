// Pair-loop instantiations for the WendlandC2 kernel (see pair_forces_table.hpp).
#include "core/physics/pair_forces_table.hpp"

namespace liqsph::detail {

template <int D>
PairForcesFn<D> wendland_pair_forces(unsigned mask) {
  return pair_table<D, kernels::WendlandC2<D>>(mask);
}
template PairForcesFn<2> wendland_pair_forces<2>(unsigned);
template PairForcesFn<3> wendland_pair_forces<3>(unsigned);

}  // namespace liqsph::detail
