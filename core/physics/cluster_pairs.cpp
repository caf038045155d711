// ClusterPairs' strips, clusters and lists (cluster_pairs.hpp), compiled once for 2 and 3
// dimensions.
#include "core/physics/cluster_pairs.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace liqsph {

namespace {

// The shift code of no shift: every image_d + 1 = 1
constexpr std::uint32_t plain_image(int dims) { return dims == 0 ? 0 : 1 + 3 * plain_image(dims - 1); }

// floor(q), clamped to [lo, hi] before it is made an int (a NaN position gives lo)
inline int clamped_floor(double q, int lo, int hi) {
  q = std::floor(q);
  return q >= lo ? (q <= hi ? static_cast<int>(q) : hi) : lo;
}

// The images of an interval [a, b] along an axis of period L from the box's origin o: the
// range of whole periods m (clamped to -1..1: a pair within the support, closer than L / 2.5,
// is seen under one of those) whose shifted box [o + mL, o + (m + 1) L) it meets.
inline void images(double a, double b, double o, double L, int& m0, int& m1) {
  if (!(L > 0)) {
    m0 = m1 = 0;
    return;
  }
  m0 = clamped_floor((a - o) / L, -1, 1);
  m1 = clamped_floor((b - o) / L, -1, 1);
}

}  // namespace

// The strips' width: the side of a square (a cube in 3D) that holds W particles at the
// fluid's mean particle volume m / rho0, so that a cluster is as wide along x as its strip
// is tall (Pall & Hess 2013 size their columns the same way, from the particle density);
// never wider than the support. A periodic axis takes a whole number of strips.
template <int D>
void ClusterPairs<D>::configure_strips(const CellGrid<D>& grid, const ParticleSet<D>& P, double radius) {
  double volume = 0;
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.kind[i] == ParticleKind::Fluid && P.rho0[i] > 0) volume += P.m[i] / P.rho0[i], ++fluid;
  const double spacing = fluid > 0 ? std::pow(volume / static_cast<double>(fluid), 1.0 / D) : 0.5 * radius;
  width = std::min(radius, std::pow(static_cast<double>(W), 1.0 / D) * spacing);
  if (!(width > 0)) width = 0.5 * radius;
  origin = grid.lower();
  strips_along[0] = 1;
  for (int d = 0; d < D; ++d) {
    const double length = grid.lengths()[d];
    period[d] = grid.periodic(d) ? length : 0.0;
    if (d == 0) continue;
    // at most as many strips as the grid has cells (cells are at least half a support)
    const int cap = std::max(1, grid.cells_along(d) * 4);
    const double along = grid.periodic(d) ? std::floor(length / width) : std::ceil(length / width);
    strips_along[d] = std::clamp(static_cast<int>(std::min(along, 1e9)), 1, cap);
    strip_width[d] = grid.periodic(d) ? length / strips_along[d] : width;
  }
}

template <int D>
std::uint32_t ClusterPairs<D>::strip_of(const V& x) const {
  std::uint32_t s = 0, stride = 1;
  for (int d = 1; d < D; ++d) {
    // outside the box: the border strip
    const int k = clamped_floor((x[d] - origin[d]) / strip_width[d], 0, strips_along[d] - 1);
    s += stride * static_cast<std::uint32_t>(k);
    stride *= static_cast<std::uint32_t>(strips_along[d]);
  }
  return s;
}

// Strip s's clusters: W particles at a time along x, a new one where the next particle lies
// further than `width` from the cluster's first. Counts them, or (fill) writes them from
// cluster `first` on.
template <int D>
std::uint32_t ClusterPairs<D>::cut_strip(std::uint32_t s, const std::vector<V>& X, bool fill, std::uint32_t first,
                                         const ParticleSet<D>& P) {
  std::uint32_t clusters = 0;
  int in_cluster = W;
  double x0 = 0;
  std::uint32_t c = first;
  auto close = [&] {
    for (int l = count[c]; l < W; ++l) particle_at[W * c + l] = kPad;
  };
  for (std::uint32_t k = strip_start[s]; k < strip_start[s + 1]; ++k) {
    const std::uint32_t i = order[k];
    const bool starts = in_cluster == W || X[i][0] > x0 + width;
    if (starts) {
      in_cluster = 0, x0 = X[i][0];
      if (fill) {
        if (clusters > 0) close(), ++c;
        count[c] = 0, has_fluid[c] = 0, has_wall[c] = 0, near_wall[c] = 0;
        lo[c] = X[i], hi[c] = X[i];
      }
      ++clusters;
    }
    ++in_cluster;
    if (!fill) continue;
    const std::uint32_t slot = static_cast<std::uint32_t>(W * c + count[c]);
    particle_at[slot] = i, slot_of[i] = slot;
    ++count[c];
    (P.kind[i] == ParticleKind::Fluid ? has_fluid : has_wall)[c] = 1;
    lo[c] = lo[c].cwiseMin(X[i]), hi[c] = hi[c].cwiseMax(X[i]);
  }
  if (fill && clusters > 0) close();
  return clusters;
}

template <int D>
void ClusterPairs<D>::form(const CellGrid<D>& grid, const ParticleSet<D>& P, const std::vector<V>& X, double radius) {
  const std::size_t n = P.size();
#pragma omp single
  {
    configure_strips(grid, P, radius);
    std::size_t strip_count = 1;
    for (int d = 1; d < D; ++d) strip_count *= static_cast<std::size_t>(strips_along[d]);
    // a counting sort by strip, each strip's particles in increasing index
    strip_start.assign(strip_count + 1, 0);
    order.resize(n);
    slot_of.resize(n);  // the strip of each particle, until its slot is known
    for (std::size_t i = 0; i < n; ++i) ++strip_start[(slot_of[i] = strip_of(X[i])) + 1];
    for (std::size_t s = 0; s < strip_count; ++s) strip_start[s + 1] += strip_start[s];
    strip_first.assign(strip_count + 1, 0);
    std::vector<std::uint32_t> next(strip_start.begin(), strip_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[next[slot_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  const std::int64_t strip_count = static_cast<std::int64_t>(strips());
  auto along = [](double x) { return x == x ? x : HUGE_VAL; };  // a NaN last: a strict order
  // along x within each strip, ties by index, so that the clusters do not depend on the team
#pragma omp for schedule(dynamic, 8)
  for (std::int64_t s = 0; s < strip_count; ++s) {
    std::sort(order.begin() + strip_start[s], order.begin() + strip_start[s + 1],
              [&](std::uint32_t i, std::uint32_t j) {
                const double xi = along(X[i][0]), xj = along(X[j][0]);
                return xi < xj || (xi == xj && i < j);
              });
    strip_first[s + 1] = cut_strip(static_cast<std::uint32_t>(s), X, false, 0, P);
  }
#pragma omp single
  {
    for (std::int64_t s = 0; s < strip_count; ++s) strip_first[s + 1] += strip_first[s];
    const std::size_t total = strip_first[strip_count];
    count.resize(total), has_fluid.resize(total), has_wall.resize(total), near_wall.resize(total);
    lo.resize(total), hi.resize(total);
    particle_at.resize(W * total);
  }
#pragma omp for schedule(dynamic, 8)
  for (std::int64_t s = 0; s < strip_count; ++s) cut_strip(static_cast<std::uint32_t>(s), X, true, strip_first[s], P);
#pragma omp single
  {
    owners.clear();
    for (std::size_t c = 0; c < count.size(); ++c)
      if (has_fluid[c] || walls_own) owners.push_back(static_cast<std::uint32_t>(c));
    begin.resize(owners.size());
    end.resize(owners.size());
    for (int code = 0; code < 27; ++code) {
      int rest = code;
      for (int d = 0; d < D; ++d, rest /= 3) shifts[code][d] = (rest % 3 - 1) * period[d];
    }
  }
}

// For owner a: the strips its box's reach meets, under each image of a periodic axis, and in
// each strip the clusters along x whose box the reach meets (a strip's boxes follow one
// another along x, so their upper ends rise: a binary search finds the first). A pair of the
// same cluster under another image is left out: no pair of particles is within the support
// there, and the loop's own-cluster mask assumes the plain image.
template <int D>
void ClusterPairs<D>::list(std::size_t k, double radius2, std::vector<Entry>& out) {
  constexpr std::uint32_t kPlainImage = plain_image(D);
  const std::uint32_t a = owners[k];
  begin[k] = static_cast<std::uint32_t>(out.size());
  const double reach = std::sqrt(radius2);
  bool near = has_wall[a] != 0;
  // per axis 1..D-1: the strips (raw, possibly past the box on a periodic axis)
  std::array<int, D> k0{}, k1{};
  for (int d = 1; d < D; ++d) {
    const double w = strip_width[d];
    const int n = strips_along[d];
    const int first = period[d] > 0 ? -n : 0, last = period[d] > 0 ? 2 * n - 1 : n - 1;  // images -1..1
    k0[d] = clamped_floor((lo[a][d] - reach - origin[d]) / w, first, last);
    k1[d] = clamped_floor((hi[a][d] + reach - origin[d]) / w, first, last);
  }
  int m0 = 0, m1 = 0;  // images along x
  images(lo[a][0] - reach, hi[a][0] + reach, origin[0], period[0], m0, m1);
  std::array<int, D> at = k0;
  while (true) {
    std::uint32_t s = 0, stride = 1, code_base = 0, place = 3;
    V shift = V::Zero();
    for (int d = 1; d < D; ++d) {
      const int n = strips_along[d];
      const int image = at[d] < 0 ? -1 : at[d] >= n ? 1 : 0;
      s += stride * static_cast<std::uint32_t>(at[d] - image * n);
      stride *= static_cast<std::uint32_t>(n);
      shift[d] = image * period[d];
      code_base += place * static_cast<std::uint32_t>(image + 1);
      place *= 3;
    }
    const std::uint32_t c0 = strip_first[s], c1 = strip_first[s + 1];
    for (int m = m0; m <= m1 && c0 < c1; ++m) {
      shift[0] = m * period[0];
      const std::uint32_t code = code_base + static_cast<std::uint32_t>(m + 1);
      const double x_lo = lo[a][0] - reach - shift[0], x_hi = hi[a][0] + reach - shift[0];
      std::uint32_t b = static_cast<std::uint32_t>(
          std::partition_point(hi.begin() + c0, hi.begin() + c1, [&](const V& h) { return h[0] < x_lo; }) - hi.begin());
      for (; b < c1 && lo[b][0] <= x_hi; ++b) {
        // each pair of fluid clusters once, by the lower; a pair with walls by the fluid one
        const bool owned = b >= a || (!has_fluid[b] && !walls_own);
        if (!owned && !(has_wall[b] && !near)) continue;  // nothing to list, nothing to learn
        if (b == a && code != kPlainImage) continue;      // itself under another image
        if (b != a) {
          double g2 = 0;  // between the boxes of a and of b seen shifted
          for (int d = 0; d < D; ++d) {
            const double g = std::max({0.0, lo[a][d] - (hi[b][d] + shift[d]), (lo[b][d] + shift[d]) - hi[a][d]});
            g2 += g * g;
          }
          if (g2 >= radius2) continue;
        }
        near |= has_wall[b] != 0;
        if (owned) out.push_back({b, code});
      }
    }
    int d = 1;  // the next strip of the block
    for (; d < D; ++d) {
      if (++at[d] <= k1[d]) break;
      at[d] = k0[d];
    }
    if (d == D) break;
  }
  near_wall[a] = near;
  end[k] = static_cast<std::uint32_t>(out.size());
}

template struct ClusterPairs<2>;
template struct ClusterPairs<3>;

}  // namespace liqsph
