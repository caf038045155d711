#pragma once
// Static stability of the square (2D) or cubic (3D) start lattice under a uniform pressure
// P > 0, for a kernel at a given h / dx.
//
// With every p equal, the symmetric pressure term (eq. 3.22) is a_i = -(2 P m / rho^2)
// sum_j grad_i W_ij = -grad_i U, U = (P m / rho^2) sum_i sum_j W_ij: the lattice is an
// equilibrium, and a stable one only where Phi = sum over pairs of W(r_ij) is at a local
// minimum. A displacement wave u_i = u exp(i k.R_i) costs
//   u^T D(k) u,  D(k) = sum_j (1 - cos k.R_j) [W'' rr^T + (W'/r)(I - rr^T)](R_j)
// (r = R_j / |R_j|), so the lattice is stable iff D(k) is positive semi-definite for every
// k: the multidimensional form of Swegle, Hicks & Attaway 1995's criterion W'' sigma > 0
// (see also Dehnen & Aly 2012, MNRAS 425:1068, on lattice stability). With the continuity
// density the modes whose discrete divergence is zero (a component of k at pi: rows that
// shear or pair) get no acoustic stiffness, so this term alone decides them. In a tank at
// rest an unstable mode grows from round-off and takes the water away from rest
// (bench/RESULTS.md, "Still water at rest").
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "core/case_spec.hpp"

namespace liqsph {

// The smoothing ratio a case gets when it names none: where lattice_min_stiffness is
// largest (bench_lattice_stability, bench/RESULTS.md "Still water at rest"). The quintic's
// square lattice is stable for h / dx in [1.20, 1.31] in 2D (best 1.21) and only just in
// [1.31, 1.34] in 3D (best 1.32, a margin of 2e-6); at the thesis's 1.05 a row-shear mode
// grows from round-off within a second in a tank at rest. The cubic spline's best is 1.21 in
// 2D (stable [1.20, 1.22]) and 1.31 in 3D (nowhere stable above 1); the Wendland C2 is stable
// at 1.38-1.39 in 2D (1.0 is stabler but has 12 neighbours) and in [0.96, 1.06] and
// [1.39, 1.46] in 3D: 1.05 (32 neighbours, a margin of 1.4e-3) is the 3D default, because a
// tank held there stays at 1e-7 sqrt(g H) while at 1.42 (margin 5e-4) and with the quintic
// at 1.32 a bulk mode grows past 1e-3 sqrt(g H) within seconds (bench/RESULTS.md, "Still
// water in 3D"). The Gaussian is nowhere stable and takes its least unstable 1.5.
inline double default_smoothing_ratio(KernelKind kernel, int dimension) {
  const bool three = dimension == 3;
  switch (kernel) {
    case KernelKind::Quintic: return three ? 1.32 : 1.21;
    case KernelKind::CubicSpline: return three ? 1.31 : 1.21;
    case KernelKind::WendlandC2: return three ? 1.05 : 1.39;
    case KernelKind::Gaussian: return 1.5;
  }
  return 1.21;
}

// The kernel a case gets when it names none: the thesis's quintic (eq. 3.11) in 2D, where
// its start lattice is stable at 1.21 dx; the Wendland C2 in 3D (the SPH codes' standard
// there, e.g. DualSPHysics, and free of the pairing instability, Dehnen & Aly 2012), where
// no quintic ratio holds a tank at rest. The thesis is 2D, and its 3D quintic constant does
// not even normalise the kernel (README, "Choices").
inline KernelKind default_kernel(int dimension) { return dimension == 3 ? KernelKind::WendlandC2 : KernelKind::Quintic; }

// min over k (k != 0, a grid over the Brillouin zone [0, pi]^D) of the smallest eigenvalue
// of D(k) / |k|^2, divided by the bulk scale sum_j (-W'(R_j)) |R_j| / D: dimensionless,
// negative where the lattice under compression is unstable. K is a kernel of
// core/kernels/kernels.hpp (its shape and dshape; W'' by a central difference of dshape).
template <class K>
double lattice_min_stiffness(double h_over_dx, int k_samples = 25) {
  constexpr int D = K::dimension;
  using Mat = Eigen::Matrix<double, D, D>;
  using Vec = Eigen::Matrix<double, D, 1>;
  const double h = h_over_dx, reach = K::support() * h;
  const int n = static_cast<int>(std::ceil(reach));
  struct Term { Vec R; Mat H; };
  std::vector<Term> terms;
  double scale = 0.0;
  int idx[3] = {-n, -n, -n};
  while (true) {
    Vec R;
    for (int d = 0; d < D; ++d) R[d] = idx[d];
    const double r = R.norm();
    if (r > 0 && r < reach) {
      const double q = r / h, e = 1e-5;
      const double w1 = K::dshape(q) / h;
      const double w2 = (K::dshape(q + e) - K::dshape(q - e)) / (2 * e) / (h * h);
      const Vec u = R / r;
      const Mat P = u * u.transpose();
      terms.push_back({R, w2 * P + (w1 / r) * (Mat::Identity() - P)});
      scale += -w1 * r / D;
    }
    int d = 0;
    while (d < D && ++idx[d] > n) idx[d++] = -n;
    if (d == D) break;
  }
  double worst = std::numeric_limits<double>::infinity();
  int kk[3] = {0, 0, 0};
  const double step = M_PI / (k_samples - 1);
  while (true) {
    Vec k;
    for (int d = 0; d < D; ++d) k[d] = kk[d] * step;
    const double k2 = k.squaredNorm();
    if (k2 > 0.05) {
      Mat Dk = Mat::Zero();
      for (const auto& t : terms) Dk += (1.0 - std::cos(k.dot(t.R))) * t.H;
      Eigen::SelfAdjointEigenSolver<Mat> es(Dk, Eigen::EigenvaluesOnly);
      worst = std::min(worst, es.eigenvalues()[0] / k2);
    }
    int d = 0;
    while (d < D && ++kk[d] >= k_samples) kk[d++] = 0;
    if (d == D) break;
  }
  return worst / scale;
}

}  // namespace liqsph
