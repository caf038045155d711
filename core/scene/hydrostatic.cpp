#include "core/scene/hydrostatic.hpp"

#include <cmath>

#include "core/kernels/kernels.hpp"

namespace liqsph {

namespace {

template <int D>
double gradient_moment(KernelKind kind, double ratio) {
  return kernels::with_kernel<D>(kind, [&](auto kernel) {
    using K = decltype(kernel);
    // Unit spacing: h = ratio, V = 1; the offsets within the support along each axis.
    const double h = ratio, gn = K::norm(h) / h;
    const int reach = static_cast<int>(std::ceil(K::support() * h));
    double m = 0.0;
    int o[3] = {0, 0, 0};
    const int span = 2 * reach + 1;
    int cells = 1;
    for (int d = 0; d < D; ++d) cells *= span;
    for (int c = 0; c < cells; ++c) {
      int rest = c;
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) {
        o[d] = rest % span - reach;
        rest /= span;
        r2 += static_cast<double>(o[d]) * o[d];
      }
      if (r2 == 0.0) continue;
      const double r = std::sqrt(r2), q = r / h;
      if (q >= K::support()) continue;
      // dW/dx_0 = gn dshape(q) x_0 / r; the moment along axis 0 (all axes are alike)
      m -= o[0] * (gn * K::dshape(q) * o[0] / r);
    }
    return m;
  });
}

}  // namespace

double lattice_gradient_moment(KernelKind kernel, int dimension, double smoothing_ratio) {
  if (dimension == 3) return gradient_moment<3>(kernel, smoothing_ratio);
  return gradient_moment<2>(kernel, smoothing_ratio);
}

double tait_hydrostatic_pressure(double rho0, double B, double gamma, double g, double depth) {
  const double s = rho0 * g * depth / B;
  if (gamma == 1.0) return B * std::expm1(s);
  const double e = (gamma - 1.0) / gamma;
  // gamma < 1 stiffens without bound: past depth B/(rho0 g (1 - gamma)) no density holds
  // the weight; the linear profile stands in there rather than an infinite pressure.
  if (!(1.0 + e * s > 0.0)) return rho0 * g * depth;
  return B * (std::pow(1.0 + e * s, 1.0 / e) - 1.0);
}

}  // namespace liqsph
