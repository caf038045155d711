// Herschel-Bulkley viscoplastic fluid (Herschel & Bulkley 1926):
//   tau = tau_min + K gd^n,   mu_eff = K gd^(n-1) + tau_min / gd,
// K the consistency index (Pa s^n) and n the flow index (n < 1 shear-thinning, n = 1 the
// Bingham law of eqs. 3.24-3.25 with mu_B = K, n > 1 shear-thickening); tau_min from
// yield_stress.hpp (constant or pressure-proportional), as the Bingham model takes it.
// mu_eff is infinite at rest (and, for n < 1, so is the power-law term alone); the shared
// regularisation block keeps it finite:
//   bilinear (thesis §3.4, bi-viscosity): mu_eff = min(mu_max, K gd^(n-1) + tau_min / gd).
//       The cap bounds the whole law, not the yield term only as bingham.cpp does, since
//       K gd^(n-1) is itself unbounded at rest for n < 1; without a yield stress and with
//       n = 1 that is min(mu_max, K) = K, so n = 1 is the Bingham model exactly. There is
//       no default mu_max (1000 K is not a viscosity unless n = 1): a case gives
//       regularisation.max_viscosity.
//   papanastasiou (Papanastasiou 1987; Mitsoulis 2007 for Herschel-Bulkley):
//       K gd^(n-1) + tau_min (1 - exp(-m gd)) / gd; it regularises the yield term only, so it
//       is refused for n < 1, whose power-law term it would leave infinite at rest.
//   none: the law as written with gd floored at 1e-12 1/s.
// Recovery of rigidity (eq. 4.4) is a Bingham reading of eta_y and is not taken here.
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rheology/regularisation.hpp"
#include "core/rheology/rheology.hpp"
#include "core/rheology/yield_stress.hpp"

namespace liqsph::rheology {

namespace {

class HerschelBulkley final : public RheologyModel {
 public:
  HerschelBulkley(const RheologySpec& r, double k, double n) : r_(r), k_(k), n_(n) {}

  RheologyState evaluate(const RheologyPoint& q) const override {
    const double tau = std::max(0.0, yield_stress_at(r_.yield_stress, q.pressure, q.pore_pressure));
    const double gd = q.shear_rate;
    RheologyState out{0.0, tau, false};
    switch (r_.regularisation) {
      case Regularisation::Bilinear: {
        const double cap = r_.max_viscosity;
        // mu_eff >= cap <=> K gd^n + tau >= cap gd: tested without dividing by gd = 0
        const double power = k_ * std::pow(gd, n_);  // K gd^n, the viscous part of tau
        const double stress = power + tau;
        if (gd > 0.0 && stress < cap * gd) {
          out.viscosity = stress / gd;
        } else if (gd > 0.0 || tau > 0.0 || n_ < 1.0) {
          out.viscosity = cap;
          out.rigid = tau > 0.0 && tau >= power;  // the yield term holds the cap (the plug)
        } else {
          out.viscosity = n_ == 1.0 ? k_ : 0.0;  // at rest without strength: K 0^(n-1)
        }
        break;
      }
      case Regularisation::Papanastasiou: {
        const double f = papanastasiou_factor(r_.papanastasiou_exponent, gd);
        out.viscosity = k_ * std::pow(gd, n_ - 1.0) + tau * f;  // n >= 1 here (make)
        break;
      }
      case Regularisation::None: {
        const double g = std::max(gd, kShearRateFloor);
        out.viscosity = k_ * std::pow(g, n_ - 1.0) + tau / g;
        break;
      }
    }
    return out;
  }
  bool has_yield_stress() const override { return true; }
  double viscosity_cap() const override {
    if (r_.regularisation == Regularisation::Bilinear) return r_.max_viscosity;
    // the power-law term grows without bound with gd for n > 1
    if (r_.regularisation == Regularisation::Papanastasiou && n_ == 1.0 && r_.yield_stress.ratio == 0)
      return k_ + r_.papanastasiou_exponent * r_.yield_stress.constant;
    return std::numeric_limits<double>::infinity();
  }
  // K is mu_eff of the power-law term at gd = 1 1/s (mu_B when n = 1, as bingham.cpp starts)
  double initial_viscosity() const override { return k_; }
  // the law at gd = 0 (the cap when bilinear); a pressure-proportional strength is unbounded
  double viscosity_at_rest() const override {
    if (r_.regularisation == Regularisation::Bilinear) return r_.max_viscosity;
    if (r_.yield_stress.ratio > 0) return std::numeric_limits<double>::infinity();
    return evaluate({0.0, 0.0, 0.0}).viscosity;
  }
  std::string describe() const override {
    std::string s = describe_yield_model("herschel_bulkley", r_);
    return s + "]";
  }

 private:
  RheologySpec r_;
  double k_ = 0.0, n_ = 1.0;
};

const params::Parameter kParameters[] = {
    {.name = "consistency_index", .unit = "Pa s^n",
     .description = "K, the consistency index (mu_B of the Bingham law when flow_index = 1)",
     .minimum = 0, .maximum = 1e12, .exclusive_minimum = true},
    {.name = "flow_index", .unit = "none",
     .description = "n, the flow index: < 1 shear-thinning, 1 Bingham, > 1 shear-thickening",
     .minimum = 0, .maximum = 3, .exclusive_minimum = true},
};

std::unique_ptr<RheologyModel> make(const MaterialSpec& material, const params::Values& v) {
  const RheologySpec& r = *material.rheology;
  const std::string& at = r.json_pointer;
  const double k = v["consistency_index"], n = v["flow_index"];
  if (r.yield_stress.constant < 0 || r.yield_stress.ratio < 0)
    throw CaseError(at + "/yield_stress", "the yield stress and its pressure ratio must be >= 0");
  if (r.regularisation == Regularisation::Bilinear && !(r.max_viscosity > 0))
    throw CaseError(at + "/regularisation/max_viscosity",
                    "herschel_bulkley's bilinear regularisation needs max_viscosity, the cap mu_max (Pa s): it "
                    "has no default, as 1000 K is a viscosity only when flow_index = 1");
  if (r.regularisation == Regularisation::Papanastasiou && !(r.papanastasiou_exponent > 0))
    throw CaseError(at + "/regularisation/exponent", "papanastasiou needs exponent m > 0 (s)");
  if (r.regularisation == Regularisation::Papanastasiou && n < 1.0)
    throw CaseError(at + "/regularisation/kind",
                    "papanastasiou regularises the yield term only and leaves K gamma-dot^(n-1) infinite at rest "
                    "for flow_index < 1: use 'bilinear' with max_viscosity");
  if (r.recovery) throw CaseError(at + "/recovery", "herschel_bulkley takes no recovery");
  return std::make_unique<HerschelBulkley>(r, k, n);
}
}  // namespace

const ModelEntry& herschel_bulkley_model() {
  static const ModelEntry entry{
      "herschel_bulkley",
      "Herschel & Bulkley 1926: tau = tau_min + K gamma-dot^n, mu_eff = K gamma-dot^(n-1) + tau_min/gamma-dot, "
      "regularised at small gamma-dot (bilinear: capped at max_viscosity, which it requires)",
      kParameters,
      {.yield_stress = Takes::Required, .regularisation = Takes::Optional, .recovery = Takes::No},
      make};
  return entry;
}

}  // namespace liqsph::rheology
