#pragma once
// Smoothing kernels W(r, h) and their radial derivatives dW/dr, in 1, 2 and 3 dimensions.
// Each kernel is a small struct so that the pair loop can be instantiated on it: the
// kernel call is then inlined, with no virtual call or switch per pair.
//
// Every kernel provides, for q = r/h:
//   support()            radius of compact support in units of h
//   sigma(), shape(q)    W = sigma / h^D shape(q); dshape(q) = d shape / dq
//   dshape_over_q(q)     dshape(q) / q, written without the division where the shape allows:
//                        the pair loop's grad W = x_ij (sigma/h^(D+2)) dshape_over_q(q)
//                        then needs no 1/r (issue 15)
//   w(q, h), dw(q, h)    W and dW/dr (not dW/dq), for code off the hot path
// The normalisation constants are chosen so that the integral of W over space is 1
// (eq. 3.3); tests check that by lattice sums in 2D and 3D.
#include <cmath>
#include <numbers>

#include "core/case_spec.hpp"

namespace liqsph::kernels {

inline constexpr double pi = std::numbers::pi;

// Quintic spline of Morris et al. (1997), thesis eq. 3.11. Support 3h.
// alpha_D = 1/(120 h), 7/(478 pi h^2), 1/(120 pi h^3) in 1, 2, 3 D.
template <int D>
struct Quintic {
  static constexpr int dimension = D;
  static double norm(double h);
  static double w(double q, double h);
  static double dw(double q, double h);
  static constexpr double support() { return 3.0; }
  static constexpr double sigma() {
    if constexpr (D == 1) return 1.0 / 120.0;
    else if constexpr (D == 2) return 7.0 / (478.0 * pi);
    else return 1.0 / (120.0 * pi);
  }
  static double shape(double q) {
    if (q >= 3.0) return 0.0;
    const double a = 3.0 - q, b = 2.0 - q, c = 1.0 - q;
    double s = a * a * a * a * a;
    if (q < 2.0) s -= 6.0 * b * b * b * b * b;
    if (q < 1.0) s += 15.0 * c * c * c * c * c;
    return s;
  }
  static double dshape(double q) {
    if (q >= 3.0) return 0.0;
    const double a = 3.0 - q, b = 2.0 - q, c = 1.0 - q;
    double s = -5.0 * a * a * a * a;
    if (q < 2.0) s += 30.0 * b * b * b * b;
    if (q < 1.0) s -= 75.0 * c * c * c * c;
    return s;
  }
  // inside q < 1 the three quartics sum to -120 q + 120 q^3 - 50 q^4
  static double dshape_over_q(double q) {
    if (q < 1.0) return -120.0 + q * q * (120.0 - 50.0 * q);
    return dshape(q) / q;
  }
};

// Cubic B-spline (Monaghan & Lattanzio 1985). Support 2h.
// sigma = 2/3, 10/(7 pi), 1/pi in 1, 2, 3 D.
template <int D>
struct CubicSpline {
  static constexpr int dimension = D;
  static double norm(double h);
  static double w(double q, double h);
  static double dw(double q, double h);
  static constexpr double support() { return 2.0; }
  static constexpr double sigma() {
    if constexpr (D == 1) return 2.0 / 3.0;
    else if constexpr (D == 2) return 10.0 / (7.0 * pi);
    else return 1.0 / pi;
  }
  static double shape(double q) {
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
    const double b = 2.0 - q;
    return 0.25 * b * b * b;
  }
  static double dshape(double q) {
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return -3.0 * q + 2.25 * q * q;
    const double b = 2.0 - q;
    return -0.75 * b * b;
  }
  static double dshape_over_q(double q) {
    if (q < 1.0) return -3.0 + 2.25 * q;
    return dshape(q) / q;
  }
};

// Wendland C2 (Wendland 1995), in the support-2h convention of Dehnen & Aly (2012):
// W = sigma (1 - q/2)^4 (2q + 1), sigma = 7/(4 pi h^2) in 2D, 21/(16 pi h^3) in 3D.
// (1D uses the Wendland C2 of that dimension: sigma = 5/(8h), W = (1 - q/2)^3 (1.5q + 1).)
template <int D>
struct WendlandC2 {
  static constexpr int dimension = D;
  static double norm(double h);
  static double w(double q, double h);
  static double dw(double q, double h);
  static constexpr double support() { return 2.0; }
  static constexpr double sigma() {
    if constexpr (D == 1) return 5.0 / 8.0;
    else if constexpr (D == 2) return 7.0 / (4.0 * pi);
    else return 21.0 / (16.0 * pi);
  }
  static double shape(double q) {
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    if constexpr (D == 1) return t * t * t * (1.5 * q + 1.0);
    else return t * t * t * t * (2.0 * q + 1.0);
  }
  static double dshape(double q) {
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    if constexpr (D == 1) return -3.0 * q * t * t;
    else return -5.0 * q * t * t * t;
  }
  static double dshape_over_q(double q) {
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    if constexpr (D == 1) return -3.0 * t * t;
    else return -5.0 * t * t * t;
  }
};

// Gaussian, thesis eq. 3.10: W = alpha_D exp(-q^2), truncated at 3h. The truncation drops
// a fraction of the integral (1.2e-4 in 2D), so alpha_D is renormalised over the truncated
// ball: 2D  pi h^2 (1 - e^-9);  3D  pi^1.5 h^3 (erf 3 - 6 e^-9 / sqrt(pi)).
template <int D>
struct Gaussian {
  static constexpr int dimension = D;
  static double norm(double h);
  static double w(double q, double h);
  static double dw(double q, double h);
  static constexpr double support() { return 3.0; }
  static double sigma() {
    const double e9 = std::exp(-9.0);
    if constexpr (D == 1) return 1.0 / (std::sqrt(pi) * std::erf(3.0));
    else if constexpr (D == 2) return 1.0 / (pi * (1.0 - e9));
    else return 1.0 / (std::pow(pi, 1.5) * (std::erf(3.0) - 6.0 * e9 / std::sqrt(pi)));
  }
  static double shape(double q) { return q >= 3.0 ? 0.0 : std::exp(-q * q); }
  static double dshape(double q) { return q >= 3.0 ? 0.0 : -2.0 * q * std::exp(-q * q); }
  static double dshape_over_q(double q) { return q >= 3.0 ? 0.0 : -2.0 * std::exp(-q * q); }
};

// W and dW/dr from a kernel's dimensionless shape: W = sigma/h^D shape(q), q = r/h.
// Loops hoist norm(h) out of the pair loop and call shape/dshape directly.
template <class K>
double kernel_norm(double h) {
  double hd = 1.0;
  for (int d = 0; d < K::dimension; ++d) hd *= h;
  return K::sigma() / hd;
}
template <class K>
double kernel_w(double q, double h) { return kernel_norm<K>(h) * K::shape(q); }
template <class K>
double kernel_dw(double q, double h) { return kernel_norm<K>(h) / h * K::dshape(q); }

template <int D> double Quintic<D>::norm(double h) { return kernel_norm<Quintic<D>>(h); }
template <int D> double Quintic<D>::w(double q, double h) { return kernel_w<Quintic<D>>(q, h); }
template <int D> double Quintic<D>::dw(double q, double h) { return kernel_dw<Quintic<D>>(q, h); }
template <int D> double CubicSpline<D>::norm(double h) { return kernel_norm<CubicSpline<D>>(h); }
template <int D> double CubicSpline<D>::w(double q, double h) { return kernel_w<CubicSpline<D>>(q, h); }
template <int D> double CubicSpline<D>::dw(double q, double h) { return kernel_dw<CubicSpline<D>>(q, h); }
template <int D> double WendlandC2<D>::norm(double h) { return kernel_norm<WendlandC2<D>>(h); }
template <int D> double WendlandC2<D>::w(double q, double h) { return kernel_w<WendlandC2<D>>(q, h); }
template <int D> double WendlandC2<D>::dw(double q, double h) { return kernel_dw<WendlandC2<D>>(q, h); }
template <int D> double Gaussian<D>::norm(double h) { return kernel_norm<Gaussian<D>>(h); }
template <int D> double Gaussian<D>::w(double q, double h) { return kernel_w<Gaussian<D>>(q, h); }
template <int D> double Gaussian<D>::dw(double q, double h) { return kernel_dw<Gaussian<D>>(q, h); }

// Calls f(KernelType{}) with the kernel named at run time, for code that is instantiated
// per kernel (the pair loops) or that only needs one evaluation (probes, tests).
template <int D, class F>
decltype(auto) with_kernel(KernelKind kind, F&& f) {
  switch (kind) {
    case KernelKind::CubicSpline: return f(CubicSpline<D>{});
    case KernelKind::WendlandC2: return f(WendlandC2<D>{});
    case KernelKind::Gaussian: return f(Gaussian<D>{});
    case KernelKind::Quintic: break;
  }
  return f(Quintic<D>{});
}

inline double kernel_support(KernelKind kind) {
  return with_kernel<2>(kind, [](auto k) { return decltype(k)::support(); });
}

// The kernel's name as cases spell it (schemas/case.schema.json, numerics.kernel).
inline const char* kernel_name(KernelKind k) {
  switch (k) {
    case KernelKind::Quintic: return "quintic";
    case KernelKind::CubicSpline: return "cubic_spline";
    case KernelKind::WendlandC2: return "wendland_c2";
    case KernelKind::Gaussian: return "gaussian";
  }
  return "quintic";
}

}  // namespace liqsph::kernels
