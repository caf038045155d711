// Newtonian fluid: a constant viscosity (eq. 3.22 as written), the material's
// dynamic_viscosity (or kinematic_viscosity times density).
#include "core/rheology/rheology.hpp"

namespace liqsph::rheology {

namespace {
class Newtonian final : public RheologyModel {
 public:
  explicit Newtonian(double mu) : mu_(mu) {}
  RheologyState evaluate(const RheologyPoint&) const override { return {mu_, 0.0, false}; }
  double viscosity_cap() const override { return mu_; }
  double initial_viscosity() const override { return mu_; }
  std::string describe() const override { return "newtonian"; }

 private:
  double mu_;
};

std::unique_ptr<RheologyModel> make(const MaterialSpec& material, const params::Values&) {
  return std::make_unique<Newtonian>(material.dynamic_viscosity);
}
}  // namespace

const ModelEntry& newtonian_model() {
  static const ModelEntry entry{"newtonian", "dynamic_viscosity, constant (eq. 3.22)", {}, {}, make};
  return entry;
}

}  // namespace liqsph::rheology
