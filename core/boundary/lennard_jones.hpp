#pragma once
// Wall particles seen from the fluid: the Lennard-Jones repulsion of eq. 3.27 and the
// wall-crossing monitor. Walls do not move, so their cell grid is built once; the pass
// visits, for each fluid particle, only the wall particles within reach.
//
// Eq. 3.27 (Monaghan 1994), a force per unit mass on the fluid particle i:
//   f = D [ (r0/r)^n1 - (r0/r)^n2 ] x_ij / r^2   for r <= r0, 0 beyond.
// A fluid particle has crossed a wall when it lies behind its nearest wall particle B
// (x_iB . n_B < 0) and within half a spacing of B's normal line, so a particle running off
// the end of a floor is not mistaken for one that went through it.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/case_spec.hpp"
#include "core/neighbours/cell_grid.hpp"
#include "core/particles/particle_set.hpp"

namespace liqsph {

// The LJ cut-off r0 a case gets when it names none: the initial spacing with zero wall
// pressure (Monaghan 1994: the repulsion is the wall), half of it with extrapolated wall
// pressure, where the pressure holds the fluid off the wall and LJ only guards against
// penetration. With r0 = dx the settled rows of a tank sit right at r0 and the force's kink
// there keeps them moving (1.7e-3 sqrt(g H) after settling, 3e-2 later); at dx / 2 it never
// engages at rest (bench/RESULTS.md, "Still water at rest").
inline double lennard_jones_cutoff(const WallSpec& w, double dx) {
  if (w.lennard_jones && w.lennard_jones->cutoff > 0) return w.lennard_jones->cutoff;
  return w.carries_pressure() ? 0.5 * dx : dx;
}

// How far from a fluid particle the wall pass looks, in spacings (or the LJ cut-off where
// that is farther): the nearest wall particle that the crossing monitor judges against lies
// within one spacing of a particle on the right side of the wall, so 1.5 finds it with room.
inline constexpr double kWallPassReach = 1.5;

template <int D>
struct WallSet {
  std::vector<Vec<D>> x, normal;
  std::vector<double> depth;
  std::vector<std::int32_t> body;  // the wall body (index into spec.bodies) of each particle
  CellGrid<D> grid;
};

struct WallCrossing {
  std::int32_t particle_id = -1;  // original id of the first particle found
  long count = 0;
};

template <int D>
struct WallPassContext {
  ParticleSet<D>* particles = nullptr;
  const std::vector<std::uint32_t>* fluid = nullptr;
  const WallSet<D>* walls = nullptr;
  std::optional<LennardJonesSpec> lj;  // with r0 resolved; absent = monitor only
  double spacing = 0.0;
  // Where set (the pair loop's near_wall, core/physics/pair_terms.hpp): only the fluid
  // slots marked 1 have a wall particle within the pass's reach. The simulation sets it when
  // the walls are SPH particles and the reach is shorter than the kernel support.
  const std::uint8_t* near_wall = nullptr;
};

// Adds the LJ force to P.a (when configured) and returns the wall crossings found.
template <int D>
WallCrossing wall_pass(WallPassContext<D>& c);

// The Lennard-Jones force (eq. 3.27) that the particles of wall body `body` exert on the
// fluid, summed: sum_i m_i f_i over fluid i and wall particles j of that body (N/m in 2D).
template <int D>
Vec<D> lennard_jones_body_force(const WallPassContext<D>& c, std::int32_t body);

}  // namespace liqsph
