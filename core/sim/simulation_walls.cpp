// Simulation<D>: compiling the wall treatment of a case (core/boundary/) into the pipeline.
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/sim/simulation.hpp"

namespace liqsph {

// The wall seam (core/boundary/wall_treatment.hpp): the treatment's passes become modules
// only when they have work, a field pass with SPH-interacting walls and a velocity pass with
// a viscous term or a strain rate to feed.
template <int D>
void Simulation<D>::compile_wall_treatment() {
  if (wall_slots_.empty()) return;
  const WallTreatmentInfo& info = wall_treatment_info(spec_.walls.treatment);
  wall_treatment_ = make_wall_treatment<D>(spec_.walls.treatment);
  wall_ctx_.particles = &P_;
  wall_ctx_.grid = &grid_;
  wall_ctx_.walls = &wall_slots_;
  wall_ctx_.fluid = &fluid_;
  wall_ctx_.kernel = spec_.kernel;
  wall_ctx_.h = h_;
  wall_ctx_.wall_volume = std::pow(dx_, D);
  const std::string tag = std::string("[") + info.name + "]";
  if (wall_treatment_->has_field_pass()) wall_pressure_.emplace("walls.pressure" + tag);
  const bool viscous = (pair_mask_ & (kViscMorris | kViscStress)) != 0 || implicit_ || need_strain_;
  if (!wall_treatment_->has_velocity_pass() || !viscous) return;
  if (implicit_)
    throw CaseError("/physics/walls/treatment",
                    std::string("the '") + info.name + "' walls take their velocity from the fluid's, which the "
                    "implicit viscosity solve does not couple: use 'adami' with no_slip 'morris_extrapolation'");
  wall_velocity_.emplace("walls.velocity" + tag);
  viscous_velocity_.assign(P_.size(), Vec<D>::Zero());
  wall_ctx_.viscous_velocity = &viscous_velocity_;
  pair_ctx_.viscous_velocity = viscous_velocity_.data();
  pre_ctx_.viscous_velocity = viscous_velocity_.data();
}

template void Simulation<2>::compile_wall_treatment();
template void Simulation<3>::compile_wall_treatment();

}  // namespace liqsph
