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
  // cluster_scratch_bytes for its fields and sums (more list entries where walls own their
  // pairs, which this leaves out)
  static std::size_t estimated_bytes(std::size_t n, std::size_t threads, bool extrapolate) {
    return cluster_scratch_bytes<D>(n, threads, extrapolate ? kFields : kPlainFields, kSums);
  }
  ClusterPairs<D> pairs;
  std::vector<double> fields;
  std::vector<std::vector<double>> partial;
  std::size_t partial_slots = 0;  // slots the partials hold, rounded up
};

}  // namespace liqsph
