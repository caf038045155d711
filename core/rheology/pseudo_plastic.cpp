// Pseudo-plastic law of Hamada & Wakamatsu (1998), thesis eq. 2.4:
//   tau = eta0 gd / (1 + gd / gd_r)  =>  mu_eff = eta0 / (1 + gd / gd_r),
// eta0 the initial viscosity and gd_r the reference shear rate at which the secant
// viscosity has halved. Finite at rest (mu_eff -> eta0), so it needs no regularisation.
#include "core/error.hpp"
#include "core/rheology/models.hpp"

namespace liqsph::rheology {

namespace {
class PseudoPlastic final : public RheologyModel {
 public:
  PseudoPlastic(double eta0, double rate_ref) : eta0_(eta0), inv_rate_ref_(1.0 / rate_ref) {}
  RheologyState evaluate(const RheologyPoint& q) const override {
    return {eta0_ / (1.0 + q.shear_rate * inv_rate_ref_), 0.0, false};
  }
  double viscosity_cap() const override { return eta0_; }
  std::string describe() const override { return "pseudo_plastic"; }

 private:
  double eta0_, inv_rate_ref_;
};
}  // namespace

std::unique_ptr<RheologyModel> make_pseudo_plastic(const MaterialSpec& material) {
  const RheologySpec& r = *material.rheology;
  if (!(r.initial_viscosity > 0))
    throw CaseError(r.json_pointer + "/initial_viscosity", "pseudo_plastic needs initial_viscosity > 0 (Pa s)");
  if (!(r.reference_shear_rate > 0))
    throw CaseError(r.json_pointer + "/reference_shear_rate",
                    "pseudo_plastic needs reference_shear_rate > 0 (1/s)");
  return std::make_unique<PseudoPlastic>(r.initial_viscosity, r.reference_shear_rate);
}

}  // namespace liqsph::rheology
