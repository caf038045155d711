#pragma once
// The wall seam (issue 13 §1). Wall particles that enter the SPH sums are particles like any
// other to the pair loop; a wall treatment only decides, before the loop, what fields they
// carry:
//   - a field pass (after the equation of state): the wall particles' p, rho and m;
//   - a velocity pass (before the strain rate): the velocity the viscous terms see at each
//     wall particle, written into WallFieldContext::viscous_velocity (fluid slots copy
//     v_eval). The continuity equation and artificial viscosity keep the wall's own velocity,
//     as English et al. 2022 and Adami et al. 2012 do: no-slip is a viscous condition.
// A new treatment is one file here plus one line in registry.cpp, and it adds no pair-loop
// instantiation. What combines with any treatment stays outside it: the Lennard-Jones
// repulsion and crossing monitor (lennard_jones.hpp), and Morris et al. 1997's extrapolated
// velocity (morris_no_slip.hpp, the pair loop's kMorrisNoSlip term), which needs the
// fluid particle of each pair and so cannot be a per-wall field.
#include <cstdint>
#include <memory>
#include <vector>

#include "core/boundary/wall_treatment_kind.hpp"
#include "core/case_spec.hpp"
#include "core/neighbours/cell_grid.hpp"
#include "core/particles/particle_set.hpp"

namespace liqsph {

template <int D>
struct WallFieldContext {
  ParticleSet<D>* particles = nullptr;
  const CellGrid<D>* grid = nullptr;
  const std::vector<std::uint32_t>* walls = nullptr;  // slots of SPH-interacting wall particles
  const std::vector<std::uint32_t>* fluid = nullptr;
  KernelKind kernel = KernelKind::Quintic;
  double h = 0.0;
  Vec<D> gravity = Vec<D>::Zero();  // the body force of this evaluation (g - a with shaking)
  double wall_volume = 0.0;         // V_w = dx^D: a wall particle's mass is rho_w V_w
  std::vector<Vec<D>>* viscous_velocity = nullptr;  // by slot; sized by the Simulation
};

template <int D>
class WallTreatment {
 public:
  virtual ~WallTreatment() = default;
  virtual bool has_field_pass() const { return false; }
  virtual void field_pass(WallFieldContext<D>&) const {}
  virtual bool has_velocity_pass() const { return false; }
  virtual void velocity_pass(WallFieldContext<D>&) const {}
};

// Wall particle b's ghost node: its mirror across the wall surface into the fluid,
// x_b + 2 d_b n_b (d_b its depth behind the surface, n_b the normal into the fluid), where
// mDBC samples the fluid (English et al. 2022).
template <int D>
inline Vec<D> ghost_node(const ParticleSet<D>& P, std::uint32_t b) {
  return P.x[b] + 2.0 * P.wall_depth[b] * P.wall_normal[b];
}

// The treatment `kind` names (core/boundary/registry.cpp).
template <int D>
std::unique_ptr<WallTreatment<D>> make_wall_treatment(WallTreatmentKind kind);

// Shared by the treatments that extrapolate to the wall particle itself (Adami et al. 2012,
// eq. 27): p_w = (sum_f p_f W + g . sum_f rho_f (x_w - x_f) W) / sum_f W, clamped at 0 so
// that walls do not pull on a free surface, rho_w from the Tait EOS and m_w = rho_w V_w
// (core/boundary/adami.cpp says why).
template <int D>
void adami_wall_pressure(WallFieldContext<D>& c);

// Copies the fluid's v_eval into viscous_velocity (its fluid slots), the part of every
// velocity pass that is not the walls'.
template <int D>
void copy_fluid_viscous_velocity(WallFieldContext<D>& c);

// A velocity pass that mirrors the fluid's smoothed velocity about the wall's
// (core/boundary/mirrored_velocity.cpp): at the wall particle, all of it (Adami et al. 2012),
// or at its ghost node, the tangential part only (English et al. 2022).
enum class MirrorRule { AtWallParticle, TangentialAtGhostNode };
template <int D>
void mirrored_wall_velocity(WallFieldContext<D>& c, MirrorRule rule);

// Writes p, rho and m of wall slot w from its density rho (p >= 0 enforced as in
// adami_wall_pressure): the Tait EOS inverted the other way round.
template <int D>
void set_wall_density(ParticleSet<D>& P, std::uint32_t w, double rho, double volume);

}  // namespace liqsph
