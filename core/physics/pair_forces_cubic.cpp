// Pair-loop instantiations for the CubicSpline kernel (see pair_forces_table.hpp).
#include "core/physics/pair_forces_table.hpp"

namespace liqsph::detail {

template <int D>
PairForcesFn<D> cubic_pair_forces(unsigned mask) {
  return pair_table<D, kernels::CubicSpline<D>>(mask);
}
template PairForcesFn<2> cubic_pair_forces<2>(unsigned);
template PairForcesFn<3> cubic_pair_forces<3>(unsigned);

}  // namespace liqsph::detail
