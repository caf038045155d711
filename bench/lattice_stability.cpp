// Where the start lattice is statically stable under compression, per kernel and
// dimension (core/kernels/lattice_stability.hpp): prints the h / dx intervals with
// lattice_min_stiffness >= 0 over [0.9, 2.5], and the value at the ratios the cases use.
//   bench_lattice_stability [step=0.01]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/kernels/kernels.hpp"
#include "core/kernels/lattice_stability.hpp"

using namespace liqsph;

template <class K>
void scan(const char* name, double step) {
  const int D = K::dimension;
  std::printf("%-10s %dD stable h/dx:", name, D);
  bool in = false;
  double from = 0, last = 0;
  const int samples = D == 3 ? 13 : 25;
  // a margin of -1e-6 ignores the round-off of the flat k -> 0 and rigid modes
  for (double r = 0.9; r <= 2.5 + 1e-9; r += step) {
    const bool stable = lattice_min_stiffness<K>(r, samples) >= -1e-6;
    if (stable && !in) from = r;
    if (!stable && in) std::printf(" [%.2f, %.2f]", from, last);
    in = stable, last = r;
  }
  if (in) std::printf(" [%.2f, %.2f]", from, last);
  std::printf("\n   min stiffness at 1.05: %+.2e, 1.2: %+.2e, 1.25: %+.2e, 1.3: %+.2e, 1.5: %+.2e\n",
              lattice_min_stiffness<K>(1.05, samples), lattice_min_stiffness<K>(1.2, samples),
              lattice_min_stiffness<K>(1.25, samples), lattice_min_stiffness<K>(1.3, samples),
              lattice_min_stiffness<K>(1.5, samples));
}

int main(int argc, char** argv) {
  double step = 0.01;
  if (argc > 1) step = std::atof(std::string(argv[1]).substr(std::string(argv[1]).find('=') + 1).c_str());
  scan<kernels::Quintic<2>>("quintic", step);
  scan<kernels::CubicSpline<2>>("cubic", step);
  scan<kernels::WendlandC2<2>>("wendland", step);
  scan<kernels::Gaussian<2>>("gaussian", step);
  scan<kernels::Quintic<3>>("quintic", step);
  scan<kernels::CubicSpline<3>>("cubic", step);
  scan<kernels::WendlandC2<3>>("wendland", step);
  scan<kernels::Gaussian<3>>("gaussian", step);
  return 0;
}
