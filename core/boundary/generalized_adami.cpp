// The generalized wall of Adami, Hu & Adams 2012 (J. Comput. Phys. 231:7057): the dummy
// particles of adami.cpp (eq. 27's extrapolated pressure), and a no-slip velocity for the
// viscous terms, eqs. 22-23: the fluid's Shepard-smoothed velocity at the wall particle,
//   v~_w = sum_f v_f W_wf / sum_f W_wf,
// mirrored about the wall's own (fixed: zero) velocity, v_w = 2 v_wall - v~_w, so that the
// velocity interpolated across the wall surface vanishes there. A wall particle with no fluid
// in reach keeps the wall's velocity. Unlike Morris et al. 1997 (morris_no_slip.hpp) the
// mirror is a per-wall field, independent of the fluid particle it meets.
#include "core/boundary/wall_treatment.hpp"

namespace liqsph {

namespace {

template <int D>
class GeneralizedAdami : public WallTreatment<D> {
 public:
  bool has_field_pass() const override { return true; }
  void field_pass(WallFieldContext<D>& c) const override { adami_wall_pressure<D>(c); }
  bool has_velocity_pass() const override { return true; }
  void velocity_pass(WallFieldContext<D>& c) const override {
    mirrored_wall_velocity<D>(c, MirrorRule::AtWallParticle);
  }
};

}  // namespace

template <int D>
std::unique_ptr<WallTreatment<D>> make_generalized_adami() {
  return std::make_unique<GeneralizedAdami<D>>();
}

template std::unique_ptr<WallTreatment<2>> make_generalized_adami<2>();
template std::unique_ptr<WallTreatment<3>> make_generalized_adami<3>();

}  // namespace liqsph
