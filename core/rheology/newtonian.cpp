// Newtonian fluid: a constant viscosity (eq. 3.22 as written).
#include <sstream>

#include "core/rheology/models.hpp"

namespace liqsph::rheology {

namespace {
class Newtonian final : public RheologyModel {
 public:
  explicit Newtonian(double mu) : mu_(mu) {}
  RheologyState evaluate(const RheologyPoint&) const override { return {mu_, 0.0, false}; }
  double viscosity_cap() const override { return mu_; }
  std::string describe() const override { return "newtonian"; }

 private:
  double mu_;
};
}  // namespace

std::unique_ptr<RheologyModel> make_newtonian(const MaterialSpec& material) {
  return std::make_unique<Newtonian>(material.dynamic_viscosity);
}

}  // namespace liqsph::rheology
