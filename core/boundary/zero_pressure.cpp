// Walls at rest with rho0 and p = 0 (Liu & Liu 2003, the code the thesis extended): no pass,
// the wall particles keep what they were built with, and the fluid leans on the Lennard-Jones
// force (eq. 3.27) and the p_i/rho_i^2 half of the pressure term.
#include "core/boundary/wall_treatment.hpp"

namespace liqsph {

namespace {
template <int D>
class ZeroPressure : public WallTreatment<D> {};
}  // namespace

template <int D>
std::unique_ptr<WallTreatment<D>> make_zero_pressure() {
  return std::make_unique<ZeroPressure<D>>();
}

template std::unique_ptr<WallTreatment<2>> make_zero_pressure<2>();
template std::unique_ptr<WallTreatment<3>> make_zero_pressure<3>();

}  // namespace liqsph
