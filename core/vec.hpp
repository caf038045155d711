#pragma once
// Fixed-size Eigen vectors and tensors shared by the whole engine.
#include <Eigen/Core>

namespace liqsph {

template <int D> using Vec = Eigen::Matrix<double, D, 1>;
template <int D> using Mat = Eigen::Matrix<double, D, D>;

}  // namespace liqsph
