// Pseudo-plastic law of Hamada & Wakamatsu (1998), thesis eq. 2.4:
//   tau = eta0 gd / (1 + gd / gd_r)  =>  mu_eff = eta0 / (1 + gd / gd_r),
// eta0 the initial viscosity and gd_r the reference shear rate at which the secant
// viscosity has halved. Finite at rest (mu_eff -> eta0), so it needs no regularisation.
// The shortest model: a law, its parameter block and its entry (see rheology.hpp).
#include "core/rheology/rheology.hpp"

namespace liqsph::rheology {

namespace {
class PseudoPlastic final : public RheologyModel {
 public:
  PseudoPlastic(double eta0, double rate_ref) : eta0_(eta0), inv_rate_ref_(1.0 / rate_ref) {}
  RheologyState evaluate(const RheologyPoint& q) const override {
    return {eta0_ / (1.0 + q.shear_rate * inv_rate_ref_), 0.0, false};
  }
  double viscosity_cap() const override { return eta0_; }
  double initial_viscosity() const override { return eta0_; }
  std::string describe() const override { return "pseudo_plastic"; }

 private:
  double eta0_, inv_rate_ref_;
};

const params::Parameter kParameters[] = {
    {.name = "initial_viscosity", .unit = "Pa s", .description = "eta0, the viscosity at rest",
     .minimum = 0, .maximum = 1e12, .exclusive_minimum = true},
    {.name = "reference_shear_rate", .unit = "1/s",
     .description = "gamma-dot_r, where the secant viscosity is eta0/2",
     .minimum = 0, .maximum = 1e9, .exclusive_minimum = true},
};

std::unique_ptr<RheologyModel> make(const MaterialSpec&, const params::Values& v) {
  return std::make_unique<PseudoPlastic>(v["initial_viscosity"], v["reference_shear_rate"]);
}
}  // namespace

const ModelEntry& pseudo_plastic_model() {
  static const ModelEntry entry{"pseudo_plastic",
                                "Hamada & Wakamatsu 1998, thesis eq. 2.4: mu_eff = eta0 / (1 + gamma-dot/gamma-dot_r)",
                                kParameters, {}, make};
  return entry;
}

}  // namespace liqsph::rheology
