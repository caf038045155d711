// The start lattice's static stability under compression (core/kernels/lattice_stability.hpp):
// the dynamical-matrix criterion against a brute-force energy of a displaced periodic
// lattice, and the windows that set the default smoothing ratio.
#include <gtest/gtest.h>

#include <cmath>

#include "core/kernels/kernels.hpp"
#include "core/kernels/lattice_stability.hpp"

namespace {

using liqsph::lattice_min_stiffness;
namespace k = liqsph::kernels;

// Phi = sum over pairs of W(r_ij) on an N x N periodic square lattice (dx = 1, minimum
// image), with particle (a, b) displaced by eps * e * cos(k . R).
template <class K>
double pair_energy(double h, int N, double kx, double ky, double ex, double ey, double eps) {
  std::vector<double> x, y;
  for (int a = 0; a < N; ++a)
    for (int b = 0; b < N; ++b) {
      const double c = std::cos(kx * a + ky * b);
      x.push_back(a + eps * ex * c);
      y.push_back(b + eps * ey * c);
    }
  double phi = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      double dx = x[i] - x[j], dy = y[i] - y[j];
      dx -= N * std::round(dx / N);
      dy -= N * std::round(dy / N);
      phi += K::shape(std::hypot(dx, dy) / h);
    }
  return phi;
}

// d2 Phi / d eps2 = (N^2 / 2) e^T D(k) e, so the sign of the brute-force curvature of the
// most dangerous mode must match the criterion: at h = 1.05 dx (the thesis's cases) the
// quintic's zig-zag mode k = (pi, 0) displaced along x lowers Phi; at 1.25 dx it raises it.
TEST(LatticeStability, CriterionMatchesTheEnergyOfADisplacedLattice) {
  const int N = 12;  // the support 3 h < N / 2 for both ratios
  const double eps = 1e-3;
  for (double h : {1.05, 1.25}) {
    double worst = 1e300;
    for (double kx : {M_PI, M_PI / 2, M_PI / 3}) {
      for (int axis = 0; axis < 2; ++axis) {
        const double ex = axis == 0, ey = axis == 1;
        const double p0 = pair_energy<k::Quintic<2>>(h, N, kx, 0, ex, ey, 0);
        const double curv = (pair_energy<k::Quintic<2>>(h, N, kx, 0, ex, ey, eps) +
                             pair_energy<k::Quintic<2>>(h, N, kx, 0, ex, ey, -eps) - 2 * p0) / (eps * eps);
        worst = std::min(worst, curv);
      }
    }
    const double crit = lattice_min_stiffness<k::Quintic<2>>(h);
    if (h == 1.05) {
      EXPECT_LT(worst, 0.0) << "brute force, h = 1.05 dx";
      EXPECT_LT(crit, -1e-3);
    } else {
      EXPECT_GT(worst, 0.0) << "brute force, h = 1.25 dx";
      EXPECT_GT(crit, 0.0);
    }
  }
}

// The windows bench_lattice_stability reports (bench/RESULTS.md): the quintic's square
// lattice is stable for h / dx in [1.20, 1.31] in 2D and unstable at the thesis's 1.05 in 2D
// and 3D; the cubic spline is stable at 1.2 dx in 2D only; the Gaussian nowhere near.
TEST(LatticeStability, WindowsOfTheShippedKernels) {
  EXPECT_LT(lattice_min_stiffness<k::Quintic<2>>(1.05), 0.0);
  EXPECT_LT(lattice_min_stiffness<k::Quintic<2>>(1.17), 0.0);
  EXPECT_GT(lattice_min_stiffness<k::Quintic<2>>(1.22), 0.0);
  EXPECT_GT(lattice_min_stiffness<k::Quintic<2>>(1.28), 0.0);
  EXPECT_LT(lattice_min_stiffness<k::Quintic<2>>(1.36), 0.0);
  EXPECT_LT(lattice_min_stiffness<k::Quintic<3>>(1.05, 13), 0.0);
  EXPECT_GT(lattice_min_stiffness<k::CubicSpline<2>>(1.2), 0.0);
  EXPECT_LT(lattice_min_stiffness<k::CubicSpline<2>>(1.3), 0.0);
  EXPECT_LT(lattice_min_stiffness<k::Gaussian<2>>(1.25), 0.0);
}

}  // namespace
