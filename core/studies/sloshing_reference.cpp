#include "core/studies/sloshing_reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace liqsph::reference {

double sloshing_frequency(const SloshingTank& tank, int n) {
  const double k = n * std::numbers::pi / tank.length;
  return std::sqrt(tank.g * k * std::tanh(k * tank.depth));
}

double sloshing_forcing_weight(const SloshingTank& tank, int n) {
  if (n % 2 == 0) return 0.0;
  const double npi = n * std::numbers::pi;
  return 4.0 * tank.length / (npi * npi);
}

std::vector<double> sloshing_mode_history(const SloshingTank& tank, int n, const std::function<double(double)>& a,
                                          const std::vector<double>& times) {
  std::vector<double> out(times.size(), 0.0);
  const double beta = sloshing_forcing_weight(tank, n);
  if (beta == 0.0) return out;
  const double w = sloshing_frequency(tank, n), w2 = w * w, f = w2 / tank.g * beta;
  // y = (eta, eta'), y' = (eta', f a(t) - w^2 eta). The forcing's own time scale is not
  // known (a record may hold kinks), so the step also resolves 1 ms, finer than any record.
  const double h_max = std::min(2.0 * std::numbers::pi / w / 400.0, 1e-3);
  double t = 0.0, eta = 0.0, deta = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double target = times[k];
    while (t < target - 1e-15) {
      const double h = std::min(h_max, target - t);
      const double a0 = a(t), a1 = a(t + 0.5 * h), a2 = a(t + h);
      const double k1e = deta, k1d = f * a0 - w2 * eta;
      const double k2e = deta + 0.5 * h * k1d, k2d = f * a1 - w2 * (eta + 0.5 * h * k1e);
      const double k3e = deta + 0.5 * h * k2d, k3d = f * a1 - w2 * (eta + 0.5 * h * k2e);
      const double k4e = deta + h * k3d, k4d = f * a2 - w2 * (eta + h * k3e);
      eta += h / 6.0 * (k1e + 2.0 * k2e + 2.0 * k3e + k4e);
      deta += h / 6.0 * (k1d + 2.0 * k2d + 2.0 * k3d + k4d);
      t += h;
    }
    out[k] = eta;
  }
  return out;
}

std::vector<double> sloshing_elevation_history(const SloshingTank& tank, double x,
                                               const std::function<double(double)>& a,
                                               const std::vector<double>& times, int modes) {
  std::vector<double> out(times.size(), 0.0);
  for (int n = 1; n <= modes; n += 2) {
    const auto eta_n = sloshing_mode_history(tank, n, a, times);
    const double c = std::cos(n * std::numbers::pi * x / tank.length);
    for (std::size_t k = 0; k < times.size(); ++k) out[k] += eta_n[k] * c;
  }
  return out;
}

}  // namespace liqsph::reference
