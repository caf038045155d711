// Smoothing kernels: normalisation (radial quadrature and lattice sums), vanishing lattice
// sum of the gradient, dW/dr against finite differences, compact support, and continuity
// at the spline knots. All four kernels, in 1D (where cheap), 2D and 3D.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/kernels/kernels.hpp"

namespace k = liqsph::kernels;

namespace {

constexpr double pi = std::numbers::pi;

// ---------------------------------------------------------------------------------------
// Test parameters per kernel and dimension.
//
// `ratio` is h/dx for the lattice-sum tests (a) and (b). Lattice sums converge to the
// integrals as h/dx grows, at a rate set by the kernel's smoothness; the error is not
// monotone in h/dx (it oscillates as lattice shells cross the knots and the support
// sphere). The ratio was chosen by scanning h/dx on a grid (quintic 1.5..8 in steps of
// 0.1; cubic spline and Wendland C2 2D 10..30, 3D 6..20 and 6..16 in steps of 0.5;
// Gaussian 2D 30..80, 3D 20..50 in steps of 1-2) and taking the smallest value from which
// *every* larger value of the scan meets both 1e-6 bounds at all eight evaluation points
// below. In brackets: the next smaller grid value and its worst error. The tests print
// the achieved errors.
//   Quintic (C4)      2D 4.7 (4.5, 4.6 give grad 1.01e-6, 1.06e-6); 3D 3.7 (3.6: 1.25e-6).
//                     Normalisation alone passes from 2.8 in 2D and 3D; the gradient
//                     sum is the stricter test.
//   Cubic spline (C2) 2D 20 (19.5: grad 1.08e-6); 3D 9.5 (9.0: 1.79e-6).
//   Wendland C2       2D 15.5 (15.0: grad 1.15e-6); 3D 8.5 (8.0: 1.00e-6).
//   Gaussian          2D 46 (45: sum 1.14e-6); 3D 38 (37: sum 1.03e-6). The truncation at
//                     3h leaves a jump of e^-9 W(0) = 1.2e-4 W(0) at the support sphere,
//                     so its lattice sums converge only algebraically and noisily.
// The C2 kernels' third derivative jumps (at the knots and, for the cubic, |r|^3 at the
// origin), which is why they need much wider lattices than the quintic for 1e-6.
// ---------------------------------------------------------------------------------------
template <class Kernel, int Dim>
struct Case {
  using K = Kernel;
  static constexpr int D = Dim;
};

struct Quintic1 : Case<k::Quintic<1>, 1> {};
struct Quintic2 : Case<k::Quintic<2>, 2> { static constexpr double ratio = 4.7; };
struct Quintic3 : Case<k::Quintic<3>, 3> { static constexpr double ratio = 3.7; };
struct Cubic1 : Case<k::CubicSpline<1>, 1> {};
struct Cubic2 : Case<k::CubicSpline<2>, 2> { static constexpr double ratio = 20.0; };
struct Cubic3 : Case<k::CubicSpline<3>, 3> { static constexpr double ratio = 9.5; };
struct Wendland1 : Case<k::WendlandC2<1>, 1> {};
struct Wendland2 : Case<k::WendlandC2<2>, 2> { static constexpr double ratio = 15.5; };
struct Wendland3 : Case<k::WendlandC2<3>, 3> { static constexpr double ratio = 8.5; };
struct Gaussian1 : Case<k::Gaussian<1>, 1> {};
struct Gaussian2 : Case<k::Gaussian<2>, 2> { static constexpr double ratio = 46.0; };
struct Gaussian3 : Case<k::Gaussian<3>, 3> { static constexpr double ratio = 38.0; };

// Interior knots of each kernel's piecewise definition (in q), plus the support.
template <class K> std::vector<double> knots();
template <> std::vector<double> knots<k::Quintic<1>>() { return {1.0, 2.0}; }
template <> std::vector<double> knots<k::Quintic<2>>() { return {1.0, 2.0}; }
template <> std::vector<double> knots<k::Quintic<3>>() { return {1.0, 2.0}; }
template <> std::vector<double> knots<k::CubicSpline<1>>() { return {1.0}; }
template <> std::vector<double> knots<k::CubicSpline<2>>() { return {1.0}; }
template <> std::vector<double> knots<k::CubicSpline<3>>() { return {1.0}; }
template <> std::vector<double> knots<k::WendlandC2<1>>() { return {}; }
template <> std::vector<double> knots<k::WendlandC2<2>>() { return {}; }
template <> std::vector<double> knots<k::WendlandC2<3>>() { return {}; }
template <> std::vector<double> knots<k::Gaussian<1>>() { return {}; }
template <> std::vector<double> knots<k::Gaussian<2>>() { return {}; }
template <> std::vector<double> knots<k::Gaussian<3>>() { return {}; }

template <class K> constexpr bool is_gaussian = false;
template <int D> constexpr bool is_gaussian<k::Gaussian<D>> = true;

// Area of the unit sphere S^(D-1) (counting both ends of the 1D "sphere").
constexpr double sphere_area(int D) { return D == 1 ? 2.0 : (D == 2 ? 2.0 * pi : 4.0 * pi); }

// Integral of f(r) S_D r^(D-1) over [0, support*h]: 5-point Gauss-Legendre on 300 equal
// panels, whose edges fall on the knots (q = 1, 2), so every panel of a spline is a single
// polynomial of degree <= 5 + 2 and integrated exactly up to round-off.
template <class K, int D, class F>
double radial_integral(double h, F&& f) {
  static const double xg[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                               0.5384693101056831, 0.9061798459386640};
  static const double wg[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};
  const int panels = 300;
  const double R = K::support() * h, dr = R / panels;
  double s = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double mid = (p + 0.5) * dr;
    for (int g = 0; g < 5; ++g) {
      const double r = mid + 0.5 * dr * xg[g];
      s += 0.5 * dr * wg[g] * f(r) * sphere_area(D) * std::pow(r, D - 1);
    }
  }
  return s;
}

struct LatticeSum {
  double sum = 0.0;                // sum_j W_j V
  std::array<double, 3> grad{};    // sum_j grad W_j V
  double grad_scale = 0.0;         // sum_j |grad W_j| V, the typical size of a gradient sum
};

// Sums over the lattice dx * Z^D as seen from the point dx * offset.
template <class K, int D>
LatticeSum lattice_sum(double dx, double h, const std::array<double, 3>& offset) {
  const int n = static_cast<int>(std::ceil(K::support() * h / dx)) + 1;
  const double V = std::pow(dx, D), R = K::support() * h;
  LatticeSum out;
  const int nz = D == 3 ? n : 0, ny = D >= 2 ? n : 0;
  for (int kz = -nz; kz <= nz; ++kz)
    for (int ky = -ny; ky <= ny; ++ky)
      for (int kx = -n; kx <= n; ++kx) {
        const double r[3] = {(offset[0] - kx) * dx, D >= 2 ? (offset[1] - ky) * dx : 0.0,
                             D == 3 ? (offset[2] - kz) * dx : 0.0};
        const double rr = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        if (rr >= R) continue;
        out.sum += K::w(rr / h, h) * V;
        if (rr > 0.0) {
          const double dw = K::dw(rr / h, h);
          for (int d = 0; d < 3; ++d) out.grad[d] += dw * r[d] / rr * V;
          out.grad_scale += std::abs(dw) * V;
        }
      }
  return out;
}

// One lattice point and seven off-lattice points (in units of dx), the off-lattice ones at
// cell centres, face and edge midpoints and generic positions.
const std::vector<std::array<double, 3>> kEvalPoints = {
    {0.0, 0.0, 0.0},   {0.5, 0.5, 0.5},   {0.31, 0.17, 0.73}, {0.5, 0.0, 0.0},
    {0.123, 0.456, 0.789}, {0.25, 0.0, 0.0}, {0.9, 0.35, 0.05}, {0.61, 0.83, 0.29}};

template <class T> class KernelLattice : public ::testing::Test {};
using LatticeCases =
    ::testing::Types<Quintic2, Quintic3, Cubic2, Cubic3, Wendland2, Wendland3, Gaussian2, Gaussian3>;
TYPED_TEST_SUITE(KernelLattice, LatticeCases);

template <class T> class KernelShape : public ::testing::Test {};
using AllCases = ::testing::Types<Quintic1, Quintic2, Quintic3, Cubic1, Cubic2, Cubic3, Wendland1,
                                  Wendland2, Wendland3, Gaussian1, Gaussian2, Gaussian3>;
TYPED_TEST_SUITE(KernelShape, AllCases);

// ---------------------------------------------------------------------------------------
// Normalisation
// ---------------------------------------------------------------------------------------

// The integral of W over space is 1 (eq. 3.3), checked by quadrature of the radial
// profile: a sharp check of the normalisation constants in 1, 2 and 3 D.
TYPED_TEST(KernelShape, RadialQuadratureIntegratesToOne) {
  using K = typename TypeParam::K;
  constexpr int D = TypeParam::D;
  for (double h : {1.0, 0.013, 2.7}) {
    const double I = radial_integral<K, D>(h, [h](double r) { return K::w(r / h, h); });
    EXPECT_NEAR(I, 1.0, 1e-12) << "h = " << h;
  }
}

// (a) sum_j W(x - x_j) V = 1 at a lattice point and at off-lattice points.
TYPED_TEST(KernelLattice, LatticeSumOfWIsOne) {
  using K = typename TypeParam::K;
  constexpr int D = TypeParam::D;
  const double dx = 0.02, h = TypeParam::ratio * dx;
  double worst = 0.0;
  for (const auto& p : kEvalPoints) {
    const LatticeSum s = lattice_sum<K, D>(dx, h, p);
    EXPECT_NEAR(s.sum, 1.0, 1e-6) << "h/dx = " << TypeParam::ratio << " at (" << p[0] << ", "
                                  << p[1] << ", " << p[2] << ") dx";
    worst = std::max(worst, std::abs(s.sum - 1.0));
  }
  std::printf("[ kernels  ] D=%d h/dx=%.1f  max |sum W V - 1| = %.2e\n", D, TypeParam::ratio, worst);
}

// (b) sum_j grad W(x - x_j) V = 0, relative to sum_j |grad W_j| V (which approximates the
// integral of |grad W|, of order 1/h: the size of the individual terms summed). At the
// lattice point the sum vanishes by symmetry; off it only by the kernel's quality.
TYPED_TEST(KernelLattice, LatticeSumOfGradWIsZero) {
  using K = typename TypeParam::K;
  constexpr int D = TypeParam::D;
  const double dx = 0.02, h = TypeParam::ratio * dx;
  // The scale itself must be what it claims: the integral of |dW/dr| over space.
  const double scale_integral =
      radial_integral<K, D>(h, [h](double r) { return std::abs(K::dw(r / h, h)); });
  double worst = 0.0;
  for (const auto& p : kEvalPoints) {
    const LatticeSum s = lattice_sum<K, D>(dx, h, p);
    const double g = std::sqrt(s.grad[0] * s.grad[0] + s.grad[1] * s.grad[1] + s.grad[2] * s.grad[2]);
    EXPECT_NEAR(s.grad_scale, scale_integral, 1e-3 * scale_integral);
    EXPECT_LE(g, 1e-6 * s.grad_scale) << "h/dx = " << TypeParam::ratio << " at (" << p[0] << ", "
                                      << p[1] << ", " << p[2] << ") dx";
    worst = std::max(worst, g / s.grad_scale);
  }
  std::printf("[ kernels  ] D=%d h/dx=%.1f  max |sum gradW V| / sum |gradW| V = %.2e "
              "(scale * h = %.3f)\n",
              D, TypeParam::ratio, worst, scale_integral * h);
}

// A 1D lattice sum with h = dx would be exact for the cubic B-spline (partition of unity);
// the radial 2D sum is not, so a too-coarse lattice must fail the 1e-6 bound. This keeps the
// lattice tests honest: they are not passing for a trivial reason.
TEST(KernelLattice, CoarseLatticeMissesTheBound) {
  const LatticeSum s = lattice_sum<k::CubicSpline<2>, 2>(1.0, 1.3, {0.31, 0.17, 0.0});
  EXPECT_GT(std::abs(s.sum - 1.0), 1e-4);
}

// ---------------------------------------------------------------------------------------
// Derivative, support and continuity
// ---------------------------------------------------------------------------------------

// (c) dw is dW/dr: central differences of w in r, at many q inside the support, away from
// the knots (by 1e-3) and from the support end (by 0.02, where dW/dr -> 0 and the relative
// truncation error of the difference grows).
TYPED_TEST(KernelShape, DerivativeMatchesCentralDifference) {
  using K = typename TypeParam::K;
  const double h = 0.37, delta = 1e-5 * h;
  const auto kn = knots<K>();
  int checked = 0;
  for (double q = 0.01; q < K::support() - 0.02; q += 0.0037) {
    bool near_knot = false;
    for (double c : kn) near_knot = near_knot || std::abs(q - c) < 1e-3;
    if (near_knot) continue;
    const double r = q * h;
    const double fd = (K::w((r + delta) / h, h) - K::w((r - delta) / h, h)) / (2.0 * delta);
    const double dw = K::dw(q, h);
    ASSERT_NEAR(dw, fd, 1e-6 * std::abs(dw)) << "q = " << q;
    ++checked;
  }
  EXPECT_GT(checked, 500);
  EXPECT_EQ(K::dw(0.0, 1.0), 0.0);  // radial symmetry: no slope at the centre
}

// dshape_over_q, which the pair loop uses instead of dshape(q) / r (issue 15), is that
// ratio: to 1e-13 relative everywhere in the support, finite at q = 0 where it is the
// limit of the ratio, and zero outside the support. (The quintic's inner piece is a
// polynomial of its own, -120 + 120 q^2 - 50 q^3: near q = 0 the ratio it is checked against
// loses digits to cancellation, three terms of order 100 summing to O(q), hence the 1/q.)
TYPED_TEST(KernelShape, DshapeOverQIsTheRatio) {
  using K = typename TypeParam::K;
  int checked = 0;
  for (double q = 1e-3; q < K::support(); q += 0.00113) {
    const double ratio = K::dshape(q) / q;
    ASSERT_NEAR(K::dshape_over_q(q), ratio, 1e-13 * std::max(1.0, std::abs(ratio)) / std::min(1.0, q)) << "q = " << q;
    ++checked;
  }
  EXPECT_GT(checked, 1700);
  const double tiny = 1e-7;
  EXPECT_NEAR(K::dshape_over_q(0.0), K::dshape(tiny) / tiny, 1e-5 * std::abs(K::dshape_over_q(0.0)));
  EXPECT_LT(K::dshape_over_q(0.0), 0.0);
  EXPECT_EQ(K::dshape_over_q(K::support()), 0.0);
  EXPECT_EQ(K::dshape_over_q(2.0 * K::support()), 0.0);
}

// Kernels scale as h^-D (w) and h^-(D+1) (dw) at fixed q.
TYPED_TEST(KernelShape, ScalesWithH) {
  using K = typename TypeParam::K;
  constexpr int D = TypeParam::D;
  for (double q : {0.0, 0.4, 1.3, 2.2 * K::support() / 3.0}) {
    EXPECT_NEAR(K::w(q, 0.5), K::w(q, 1.0) * std::pow(2.0, D), 1e-12 * K::w(q, 0.5));
    EXPECT_NEAR(K::dw(q, 0.5), K::dw(q, 1.0) * std::pow(2.0, D + 1),
                1e-12 * std::abs(K::dw(q, 0.5)));
  }
}

// (d) Compact support: zero at and beyond support(), positive and decreasing inside.
TYPED_TEST(KernelShape, CompactSupport) {
  using K = typename TypeParam::K;
  const double h = 0.7, s = K::support();
  for (double q : {s, s * (1.0 + 1e-12), s + 1e-6, s + 0.5, 10.0 * s}) {
    EXPECT_EQ(K::w(q, h), 0.0) << "q = " << q;
    EXPECT_EQ(K::dw(q, h), 0.0) << "q = " << q;
  }
  const double inside = s * (1.0 - 1e-6);
  EXPECT_GT(K::w(inside, h), 0.0);
  EXPECT_LT(K::dw(inside, h), 0.0);
  for (double q = 1e-3; q < s; q += 1e-3) {
    ASSERT_GT(K::w(q, h), 0.0) << "q = " << q;
    ASSERT_LT(K::dw(q, h), 0.0) << "q = " << q;
  }
}

TEST(KernelSupport, KernelSupportByKind) {
  EXPECT_EQ(k::kernel_support(liqsph::KernelKind::Quintic), 3.0);
  EXPECT_EQ(k::kernel_support(liqsph::KernelKind::CubicSpline), 2.0);
  EXPECT_EQ(k::kernel_support(liqsph::KernelKind::WendlandC2), 2.0);
  EXPECT_EQ(k::kernel_support(liqsph::KernelKind::Gaussian), 3.0);
}

// (e) W and dW/dr are continuous at the knots; the splines also reach zero smoothly at the
// support. The Gaussian is the exception at its truncation radius: it drops by exactly
// alpha_D e^-9 there (the documented truncation), so that jump is checked instead.
TYPED_TEST(KernelShape, ContinuousAtKnots) {
  using K = typename TypeParam::K;
  const double h = 1.0, eps = 1e-10;
  const double w0 = K::w(0.0, h), dscale = std::abs(K::dw(1.0, h));
  for (double c : knots<K>()) {
    EXPECT_NEAR(K::w(c - eps, h), K::w(c + eps, h), 1e-8 * w0) << "knot q = " << c;
    EXPECT_NEAR(K::w(c - eps, h), K::w(c, h), 1e-8 * w0) << "knot q = " << c;
    EXPECT_NEAR(K::dw(c - eps, h), K::dw(c + eps, h), 1e-8 * dscale) << "knot q = " << c;
  }
  const double s = K::support();
  if constexpr (is_gaussian<K>) {
    EXPECT_NEAR(K::w(s - eps, h), w0 * std::exp(-9.0), 1e-8 * w0);
  } else {
    EXPECT_NEAR(K::w(s - 1e-5, h), 0.0, 1e-10 * w0);
    EXPECT_NEAR(K::dw(s - 1e-5, h), 0.0, 1e-8 * dscale);
  }
}

// The dispatcher hands out the kernel that was asked for.
TEST(KernelDispatch, WithKernelPicksTheNamedKernel) {
  using liqsph::KernelKind;
  auto w_at = [](KernelKind kind) {
    return k::with_kernel<2>(kind, [](auto kern) { return decltype(kern)::w(0.5, 1.0); });
  };
  EXPECT_EQ(w_at(KernelKind::Quintic), k::Quintic<2>::w(0.5, 1.0));
  EXPECT_EQ(w_at(KernelKind::CubicSpline), k::CubicSpline<2>::w(0.5, 1.0));
  EXPECT_EQ(w_at(KernelKind::WendlandC2), k::WendlandC2<2>::w(0.5, 1.0));
  EXPECT_EQ(w_at(KernelKind::Gaussian), k::Gaussian<2>::w(0.5, 1.0));
}

}  // namespace
