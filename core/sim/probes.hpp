#pragma once
// Probes: what a run records as time series.
//   particle       the fluid particle nearest `position` at t = 0; any particle field
//   line           SPH interpolation along a segment, Shepard-normalised
//                  f(x) = sum_j V_j f_j W(x - x_j) / sum_j V_j W(x - x_j) over fluid j;
//                  a vector field becomes one profile per component (<field>_x, ...), and
//                  "support" (the Shepard sum, 0 where no fluid is near) tells a user which
//                  samples to trust
//   surge_front    largest x of a fluid particle, plus half a spacing (the particle's
//                  extent, so that a column of width a starts at x = a exactly)
//   column_height  largest y of a fluid particle in the strip [wall_x, wall_x + width],
//                  plus half a spacing (the thesis's h_i at the wall, Fig. 3.11)
//   force          the force the fluid exerts on a wall body (pressure, viscous, artificial
//                  viscosity and Lennard-Jones parts; core/sim/body_force.cpp), N/m in 2D
#include <vector>

#include "core/results.hpp"
#include "core/sim/simulation.hpp"

namespace liqsph {

// The quantities probe ps records in a run of `dimension` dimensions, with their units and
// widths, as its RunHeader layout lists them (a study's quantity reads one of them: checked
// before the members run); CaseError for a field no probe records.
std::vector<ProbeQuantity> probe_quantities(const ProbeSpec& ps, int dimension);

template <int D>
class ProbeRecorder {
 public:
  ProbeRecorder(const CaseSpec& spec, const Simulation<D>& sim);
  const std::vector<ProbeLayout>& layouts() const { return layouts_; }
  // Appends one sample per probe, taken from the simulation's current state.
  // Non-const: a force probe evaluates the pair forces again (and restores them).
  void sample(Simulation<D>& sim, std::vector<ProbeSample>& out) const;

  // The original particle id each probe follows (-1: not a particle probe). They are
  // chosen from the positions at t = 0, so a resumed run takes them from its checkpoint.
  std::vector<std::int32_t> tracked_ids() const;
  void set_tracked_ids(const std::vector<std::int32_t>& ids);

 private:
  struct Tracked {
    ProbeKind kind;
    std::int32_t particle_id = -1;
    std::int32_t body = -1;  // force
    std::vector<Vec<D>> points;
    std::vector<std::string> fields;
    double strip_lo = 0, strip_hi = 0;
  };
  std::vector<ProbeLayout> layouts_;
  std::vector<Tracked> tracked_;
  double dx_ = 0.0;
};

// Writes the value of particle field `name` of slot i into out (D values for vectors).
template <int D>
void particle_field_value(const ParticleSet<D>& P, std::uint32_t i, const std::string& name,
                          std::vector<double>& out);

}  // namespace liqsph
