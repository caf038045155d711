// Maps (kernel, term mask) chosen at run time to the loop instantiated for it.
#include <stdexcept>

#include "core/physics/pair_forces_table.hpp"

namespace liqsph {

template <int D>
PairForcesFn<D> find_pair_forces(KernelKind kernel, unsigned mask) {
  PairForcesFn<D> fn = nullptr;
  switch (kernel) {
    case KernelKind::Quintic: fn = detail::quintic_pair_forces<D>(mask); break;
    case KernelKind::CubicSpline: fn = detail::cubic_pair_forces<D>(mask); break;
    case KernelKind::WendlandC2: fn = detail::wendland_pair_forces<D>(mask); break;
    case KernelKind::Gaussian: fn = detail::gaussian_pair_forces<D>(mask); break;
  }
  if (!fn) throw std::invalid_argument("no pair loop for this combination of terms");
  return fn;
}

bool cluster_pair_loop_covers(KernelKind kernel, unsigned mask) {
  switch (kernel) {
    case KernelKind::Quintic: return cluster_loop_covers<kernels::Quintic<2>>(mask);
    case KernelKind::CubicSpline: return cluster_loop_covers<kernels::CubicSpline<2>>(mask);
    case KernelKind::WendlandC2: return cluster_loop_covers<kernels::WendlandC2<2>>(mask);
    case KernelKind::Gaussian: return cluster_loop_covers<kernels::Gaussian<2>>(mask);
  }
  return false;
}

template PairForcesFn<2> find_pair_forces<2>(KernelKind, unsigned);
template PairForcesFn<3> find_pair_forces<3>(KernelKind, unsigned);

}  // namespace liqsph
