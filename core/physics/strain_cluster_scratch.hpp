#pragma once
// What the strain-rate pass in SIMD lanes (strain_rate_clusters.hpp) keeps between steps, so
// that it does not allocate: its own cluster layout (a wall cluster owns its pairs there when
// the walls are targets), the fields copied into slot order, and each thread's partial sums
// of the velocity gradient in slot order (zero between calls: the pass clears what it reads).
#include <cstddef>
#include <vector>

#include "core/physics/cluster_pairs.hpp"

namespace liqsph {

template <int D>
struct StrainClusterScratch {
  // fields, each W lanes of a cluster's block; the normal and depth with the no-slip
  // extrapolation only
  enum Field : int { kX = 0, kV = D, kMass = 2 * D, kTarget, kWall, kNormal, kDepth = kNormal + D, kFields };
  static constexpr int kPlainFields = kNormal;
  static constexpr int kSums = D * D;  // grad v, row by row
  // What it holds for n particles on `threads` threads once it has run, as
  // ClusterScratch::estimated_bytes counts the pair loop's: the padded slots (1.25 per
  // particle in 2D, 1.65 in 3D), each with its fields and its partial sums per thread (with
  // their 25 % margin), and per cluster its box and about 12 list entries (more where walls
  // own their pairs, which this leaves out).
  static std::size_t estimated_bytes(std::size_t n, std::size_t threads, bool extrapolate) {
    const double padding = D == 2 ? 1.25 : 1.65;
    const double slots = padding * static_cast<double>(n), clusters = slots / ClusterPairs<D>::W;
    const double fields = extrapolate ? kFields : kPlainFields;
    const double per_slot = 8.0 * (fields + 1.25 * static_cast<double>(threads) * kSums) + 4.0;
    const double per_cluster = 4 + 4 * (D + 1) + 16 * D + 12 + 12 * sizeof(typename ClusterPairs<D>::Entry);
    return static_cast<std::size_t>(slots * per_slot + clusters * per_cluster + 8.0 * static_cast<double>(n));
  }
  ClusterPairs<D> pairs;
  std::vector<double> fields;
  std::vector<std::vector<double>> partial;
  std::size_t partial_slots = 0;  // slots the partials hold, rounded up
};

}  // namespace liqsph
