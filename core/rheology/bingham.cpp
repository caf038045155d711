// Bingham viscoplastic fluid, thesis eqs. 3.24-3.25 (Uzuoka et al. 1998):
//   tau = tau_min + eta_y gd,   mu_eff = eta_y + tau_min / gd,
// with tau_min from yield_stress.hpp (constant or pressure-proportional) and eta_y either
// the plastic viscosity mu_B or the recovery law of eq. 4.4 (recovery_law.hpp).
// mu_eff is infinite at rest; the regularisation keeps it finite:
//   bilinear (thesis §3.4; the bi-viscosity model of O'Donovan & Tanner 1984):
//       mu_eff = eta_y + min(tau_min / gd, mu_max - mu_B), i.e. min(mu_max, mu_B +
//       tau_min / gd) without recovery; the default mu_max = 1000 mu_B is the usual
//       bi-viscosity ratio. mu_max sets how rigid the plug is and, through h^2 / nu, the
//       explicit time step: the run reports both. The cap regularises the yield term only:
//       a recovered eta_y (eq. 4.4) adds to it uncapped, which is why the thesis's steep
//       recovery slopes needed dt = 1e-5 s (§4.3.4) and why a fixed dt then meets the
//       viscous time-step monitor.
//   papanastasiou (Papanastasiou 1987): eta_y + tau_min (1 - exp(-m gd)) / gd, which tends
//       to eta_y + m tau_min at rest.
//   none: eq. 3.25 with gd floored at 1e-12 1/s.
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rheology/regularisation.hpp"
#include "core/rheology/rheology.hpp"
#include "core/rheology/recovery_law.hpp"
#include "core/rheology/yield_stress.hpp"

namespace liqsph::rheology {

namespace {

class Bingham final : public RheologyModel {
 public:
  Bingham(const RheologySpec& r, double mu_b) : r_(r), mu_b_(mu_b), cap_(bilinear_cap(r, mu_b)) {}

  // mu_max of the bilinear law: max_viscosity, or 1000 mu_B when it is not given
  static double bilinear_cap(const RheologySpec& r, double mu_b) {
    return r.max_viscosity > 0 ? r.max_viscosity : 1000.0 * mu_b;
  }

  double plastic_viscosity(double strain) const {
    return r_.recovery ? recovered_viscosity(*r_.recovery, strain) : mu_b_;
  }

  RheologyState evaluate(const RheologyPoint& q) const override {
    const double eta = plastic_viscosity(q.strain);
    const double tau = yield_stress_at(r_.yield_stress, q.pressure, q.pore_pressure);
    const double gd = q.shear_rate;
    RheologyState out{eta, tau, false};
    if (tau <= 0.0) return out;  // no strength (e.g. R p with p <= 0): eta_y alone
    switch (r_.regularisation) {
      case Regularisation::Bilinear: {
        // the cap bounds the yield term: eta_y + min(tau/gd, mu_max - mu_B); without
        // recovery (eta_y = mu_B) that is min(mu_max, mu_B + tau/gd)
        const double room = cap_ - mu_b_;
        // tau / gd >= room <=> gd <= tau / room: tested without dividing by 0
        out.rigid = tau >= room * gd;
        out.viscosity = eta + (out.rigid ? room : tau / gd);
        break;
      }
      case Regularisation::Papanastasiou: {
        const double f = papanastasiou_factor(r_.papanastasiou_exponent, gd);
        out.viscosity = eta + tau * f;
        break;
      }
      case Regularisation::None:
        out.viscosity = eta + tau / std::max(gd, kShearRateFloor);
        break;
    }
    return out;
  }
  bool has_yield_stress() const override { return true; }
  bool needs_strain() const override { return r_.recovery.has_value(); }
  double viscosity_cap() const override {
    if (r_.recovery) {  // eta_y(gamma) is not bounded by the regularisation, only by its own cap
      if (!(r_.recovery->max_viscosity > 0)) return std::numeric_limits<double>::infinity();
      const double eta_max = std::max(r_.recovery->max_viscosity, r_.recovery->A);
      if (r_.regularisation == Regularisation::Bilinear) return eta_max + cap_ - mu_b_;
      if (r_.regularisation == Regularisation::Papanastasiou && r_.yield_stress.ratio == 0)
        return eta_max + r_.papanastasiou_exponent * r_.yield_stress.constant;
      return std::numeric_limits<double>::infinity();
    }
    switch (r_.regularisation) {
      case Regularisation::Bilinear: return cap_;
      case Regularisation::Papanastasiou:
        if (r_.yield_stress.ratio == 0)
          return mu_b_ + r_.papanastasiou_exponent * r_.yield_stress.constant;
        return std::numeric_limits<double>::infinity();
      case Regularisation::None: return std::numeric_limits<double>::infinity();
    }
    return cap_;
  }
  double initial_viscosity() const override { return mu_b_; }
  // mu_eff at gd = 0: the bilinear cap, mu_B + m tau_min for papanastasiou (with a constant
  // strength; a pressure-proportional one is bounded only by the pressure, so the cap stands
  // in), unbounded unregularised
  double viscosity_at_rest() const override {
    if (r_.regularisation == Regularisation::Bilinear || r_.recovery) return cap_;
    const double at_rest = viscosity_cap();
    return std::isfinite(at_rest) ? at_rest : cap_;
  }
  std::string describe() const override {
    std::string s = describe_yield_model("bingham", r_);
    if (r_.recovery) s += r_.recovery->continuous ? ",recovery.continuous" : ",recovery";
    return s + "]";
  }

 private:
  RheologySpec r_;
  double mu_b_ = 0.0;
  double cap_ = 0.0;
};

const params::Parameter kParameters[] = {
    {.name = "plastic_viscosity", .unit = "Pa s",
     .description = "mu_B, the plastic viscosity (the thesis's 'yield viscosity' eta_y, Tables 3.6, 4.2, 4.5)",
     .minimum = 0, .maximum = 1e12},
};

std::unique_ptr<RheologyModel> make(const MaterialSpec& material, const params::Values& v) {
  const RheologySpec& r = *material.rheology;
  const std::string& at = r.json_pointer;
  const double mu_b = v["plastic_viscosity"];
  if (r.yield_stress.constant < 0 || r.yield_stress.ratio < 0)
    throw CaseError(at + "/yield_stress", "the yield stress and its pressure ratio must be >= 0");
  if (r.regularisation == Regularisation::Bilinear) {
    const double cap = Bingham::bilinear_cap(r, mu_b);
    if (!(cap > mu_b) || !(cap > 0))
      throw CaseError(at + "/regularisation/max_viscosity",
                      "the bilinear cap max_viscosity must exceed plastic_viscosity (give max_viscosity "
                      "when plastic_viscosity is 0)");
  }
  if (r.regularisation == Regularisation::Papanastasiou && !(r.papanastasiou_exponent > 0))
    throw CaseError(at + "/regularisation/exponent", "papanastasiou needs exponent m > 0 (s)");
  if (r.recovery) {
    const RecoverySpec& rc = *r.recovery;
    if (!(rc.critical_strain > 0)) throw CaseError(at + "/recovery/critical_strain", "critical_strain must be > 0");
    if (!(rc.A >= 0)) throw CaseError(at + "/recovery/A", "A must be >= 0 (Pa s)");
  }
  return std::make_unique<Bingham>(r, mu_b);
}
}  // namespace

const ModelEntry& bingham_model() {
  static const ModelEntry entry{
      "bingham",
      "thesis eqs. 3.24-3.25: tau = tau_min + mu_B gamma-dot, mu_eff = mu_B + tau_min/gamma-dot, regularised at "
      "small gamma-dot",
      kParameters,
      {.yield_stress = Takes::Required, .regularisation = Takes::Optional, .recovery = Takes::Optional},
      make};
  return entry;
}

}  // namespace liqsph::rheology
