#pragma once
// Smoothing kernels W(r, h) and their radial derivatives dW/dr, in 1, 2 and 3 dimensions.
// Each kernel is a small struct so that the pair loop can be instantiated on it: the
// kernel call is then inlined, with no virtual call or switch per pair.
//
// Every kernel provides, for q = r/h:
//   support()            radius of compact support in units of h
//   w(q, h)              W
//   dw(q, h)             dW/dr (not dW/dq)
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
  static constexpr double support() { return 3.0; }
  static constexpr double sigma() {
    if constexpr (D == 1) return 1.0 / 120.0;
    else if constexpr (D == 2) return 7.0 / (478.0 * pi);
    else return 1.0 / (120.0 * pi);
  }
  static double norm(double h) { return sigma() / std::pow(h, D); }
  static double w(double q, double h) {
    if (q >= 3.0) return 0.0;
    const double a = 3.0 - q, b = 2.0 - q, c = 1.0 - q;
    double s = a * a * a * a * a;
    if (q < 2.0) s -= 6.0 * b * b * b * b * b;
    if (q < 1.0) s += 15.0 * c * c * c * c * c;
    return norm(h) * s;
  }
  static double dw(double q, double h) {
    if (q >= 3.0) return 0.0;
    const double a = 3.0 - q, b = 2.0 - q, c = 1.0 - q;
    double s = -5.0 * a * a * a * a;
    if (q < 2.0) s += 30.0 * b * b * b * b;
    if (q < 1.0) s -= 75.0 * c * c * c * c;
    return norm(h) * s / h;
  }
};

// Cubic B-spline (Monaghan & Lattanzio 1985). Support 2h.
// sigma = 2/3, 10/(7 pi), 1/pi in 1, 2, 3 D.
template <int D>
struct CubicSpline {
  static constexpr double support() { return 2.0; }
  static constexpr double sigma() {
    if constexpr (D == 1) return 2.0 / 3.0;
    else if constexpr (D == 2) return 10.0 / (7.0 * pi);
    else return 1.0 / pi;
  }
  static double norm(double h) { return sigma() / std::pow(h, D); }
  static double w(double q, double h) {
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return norm(h) * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const double b = 2.0 - q;
    return norm(h) * 0.25 * b * b * b;
  }
  static double dw(double q, double h) {
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return norm(h) * (-3.0 * q + 2.25 * q * q) / h;
    const double b = 2.0 - q;
    return norm(h) * (-0.75 * b * b) / h;
  }
};

// Wendland C2 (Wendland 1995), in the support-2h convention of Dehnen & Aly (2012):
// W = sigma (1 - q/2)^4 (2q + 1), sigma = 7/(4 pi h^2) in 2D, 21/(16 pi h^3) in 3D.
// (1D uses the Wendland C2 of that dimension: sigma = 5/(8h), W = (1 - q/2)^3 (1.5q + 1).)
template <int D>
struct WendlandC2 {
  static constexpr double support() { return 2.0; }
  static constexpr double sigma() {
    if constexpr (D == 1) return 5.0 / 8.0;
    else if constexpr (D == 2) return 7.0 / (4.0 * pi);
    else return 21.0 / (16.0 * pi);
  }
  static double norm(double h) { return sigma() / std::pow(h, D); }
  static double w(double q, double h) {
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    if constexpr (D == 1) return norm(h) * t * t * t * (1.5 * q + 1.0);
    else return norm(h) * t * t * t * t * (2.0 * q + 1.0);
  }
  static double dw(double q, double h) {
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    if constexpr (D == 1) return norm(h) * (-3.0 * q * t * t) / h;
    else return norm(h) * (-5.0 * q * t * t * t) / h;
  }
};

// Gaussian, thesis eq. 3.10: W = alpha_D exp(-q^2), truncated at 3h. The truncation drops
// a fraction of the integral (1.2e-4 in 2D), so alpha_D is renormalised over the truncated
// ball: 2D  pi h^2 (1 - e^-9);  3D  pi^1.5 h^3 (erf 3 - 6 e^-9 / sqrt(pi)).
template <int D>
struct Gaussian {
  static constexpr double support() { return 3.0; }
  static double sigma() {
    const double e9 = std::exp(-9.0);
    if constexpr (D == 1) return 1.0 / (std::sqrt(pi) * std::erf(3.0));
    else if constexpr (D == 2) return 1.0 / (pi * (1.0 - e9));
    else return 1.0 / (std::pow(pi, 1.5) * (std::erf(3.0) - 6.0 * e9 / std::sqrt(pi)));
  }
  static double norm(double h) {
    static const double s = sigma();
    return s / std::pow(h, D);
  }
  static double w(double q, double h) { return q >= 3.0 ? 0.0 : norm(h) * std::exp(-q * q); }
  static double dw(double q, double h) {
    return q >= 3.0 ? 0.0 : norm(h) * (-2.0 * q) * std::exp(-q * q) / h;
  }
};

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

}  // namespace liqsph::kernels
