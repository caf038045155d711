#pragma once
// Fixed-size Eigen vectors and tensors shared by the whole engine.
#include <array>

#include <Eigen/Core>

namespace liqsph {

template <int D> using Vec = Eigen::Matrix<double, D, 1>;
template <int D> using Mat = Eigen::Matrix<double, D, D>;

// The first D components of a case's 3-component point (core/case_spec.hpp's Point).
template <int D>
Vec<D> to_vec(const std::array<double, 3>& p) {
  Vec<D> v;
  for (int d = 0; d < D; ++d) v[d] = p[d];
  return v;
}

}  // namespace liqsph
