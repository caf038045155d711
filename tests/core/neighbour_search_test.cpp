// CellGrid neighbour search against brute force: random clouds in 2D and 3D, with and
// without periodic axes (minimum image), several radii, and points on the box's edges.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/neighbours/cell_grid.hpp"

using liqsph::CellGrid;
using liqsph::Vec;

namespace {

template <int D>
struct Found {
  std::uint32_t j;
  double r2;
  Vec<D> xij;
};

template <int D>
Vec<D> make_vec(const std::array<double, 3>& a) {
  Vec<D> v;
  for (int d = 0; d < D; ++d) v[d] = a[d];
  return v;
}

// Random points in [lo, hi) plus points on and next to every face, edge and corner: exactly
// at lo, just above lo, just below hi.
template <int D>
std::vector<Vec<D>> make_cloud(const Vec<D>& lo, const Vec<D>& hi, int n_random,
                               std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<D>> x;
  const Vec<D> L = hi - lo;
  for (int i = 0; i < n_random; ++i) {
    Vec<D> p;
    for (int d = 0; d < D; ++d) p[d] = lo[d] + u(rng) * L[d];
    x.push_back(p);
  }
  // Edge coordinates per axis: on lo, 1e-9 L inside of lo and of hi, and 1e-3 L inside.
  const double frac[] = {0.0, 1e-9, 1e-3, 1.0 - 1e-3, 1.0 - 1e-9};
  int combos = 1;
  for (int d = 0; d < D; ++d) combos *= 5;
  for (int c = 0; c < combos; ++c) {
    Vec<D> p;
    int rest = c;
    for (int d = 0; d < D; ++d) {
      p[d] = lo[d] + frac[rest % 5] * L[d];
      rest /= 5;
    }
    x.push_back(p);
  }
  // Points on one face with the other coordinates random.
  for (int d = 0; d < D; ++d)
    for (int i = 0; i < 20; ++i) {
      Vec<D> p;
      for (int e = 0; e < D; ++e) p[e] = lo[e] + u(rng) * L[e];
      p[d] = (i % 2 == 0) ? lo[d] : hi[d] - 1e-12 * L[d];
      x.push_back(p);
    }
  return x;
}

// Brute force over all images x_j + s, s in {-L, 0, +L} along periodic axes (0 along the
// others). The image shift is added to x_j before subtracting, as the grid does, so r2 and
// x_ij are bit-identical when both find the same image.
template <int D>
std::vector<Vec<D>> image_shifts(const Vec<D>& L, const std::array<bool, 3>& periodic) {
  std::vector<Vec<D>> shifts;
  int images = 1;
  for (int d = 0; d < D; ++d) images *= 3;
  for (int m = 0; m < images; ++m) {
    Vec<D> shift = Vec<D>::Zero();
    bool valid = true;
    int rest = m;
    for (int d = 0; d < D; ++d) {
      const int o = rest % 3 - 1;
      rest /= 3;
      if (o != 0 && !periodic[d]) valid = false;
      shift[d] = o * L[d];
    }
    if (valid) shifts.push_back(shift);
  }
  return shifts;
}

template <int D>
std::vector<Found<D>> brute_force(const Vec<D>& xi, double radius2, const std::vector<Vec<D>>& x,
                                  const std::vector<Vec<D>>& shifts) {
  std::vector<Found<D>> out;
  for (std::uint32_t j = 0; j < x.size(); ++j)
    for (const auto& shift : shifts) {
      const Vec<D> xij = xi - (x[j] + shift);
      const double r2 = xij.squaredNorm();
      if (r2 < radius2) out.push_back({j, r2, xij});
    }
  return out;
}

template <int D>
std::vector<Found<D>> grid_search(const CellGrid<D>& grid, const Vec<D>& xi, double radius2,
                                  const std::vector<Vec<D>>& x) {
  std::vector<Found<D>> out;
  grid.for_each_neighbour(xi, radius2, x, [&](std::uint32_t j, const Vec<D>& xij, double r2) {
    out.push_back({j, r2, xij});
  });
  return out;
}

template <int D>
void sort_by_j(std::vector<Found<D>>& v) {
  std::sort(v.begin(), v.end(), [](const Found<D>& a, const Found<D>& b) {
    return a.j != b.j ? a.j < b.j : a.r2 < b.r2;
  });
}

struct Config {
  std::string name;
  std::array<bool, 3> periodic;
  double cell;                   // search radius given to configure()
  std::vector<double> radii;     // query radii, each <= cell
};

// Checks every point of the cloud as a query point against brute force; counts the (i, j)
// pairs found into *pairs and the points into *points.
template <int D>
void check_against_brute_force(const Vec<D>& lo, const Vec<D>& hi, const Config& cfg,
                               int n_random, std::uint64_t seed, long* pairs, long* points) {
  const auto x = make_cloud<D>(lo, hi, n_random, seed);
  const Vec<D> L = hi - lo;
  CellGrid<D> grid;
  grid.configure(lo, hi, cfg.cell, cfg.periodic);
  grid.build(x);
  const auto shifts = image_shifts<D>(L, cfg.periodic);
  const double largest = *std::max_element(cfg.radii.begin(), cfg.radii.end());
  *pairs = 0;
  *points = static_cast<long>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto all = brute_force<D>(x[i], largest * largest, x, shifts);
    for (double radius : cfg.radii) {
      const double r2max = radius * radius;
      std::vector<Found<D>> expect;
      for (const auto& f : all)
        if (f.r2 < r2max) expect.push_back(f);
      auto got = grid_search<D>(grid, x[i], r2max, x);
      sort_by_j(expect);
      sort_by_j(got);
      // The brute force itself finds no particle through two images (radius < L/2).
      for (std::size_t k = 1; k < expect.size(); ++k)
        ASSERT_NE(expect[k].j, expect[k - 1].j) << cfg.name;
      ASSERT_EQ(got.size(), expect.size())
          << cfg.name << ": i = " << i << ", radius = " << radius;
      for (std::size_t k = 0; k < got.size(); ++k) {
        ASSERT_EQ(got[k].j, expect[k].j) << cfg.name << ": i = " << i << ", radius = " << radius;
        // the grid subtracts the image shift from x_i, the brute force adds it to x_j:
        // equal up to rounding
        ASSERT_NEAR(got[k].r2, expect[k].r2, 1e-12 * L.squaredNorm()) << cfg.name << ": i = " << i << ", j = " << got[k].j;
        ASSERT_LE((got[k].xij - expect[k].xij).cwiseAbs().maxCoeff(), 1e-12 * L.maxCoeff()) << cfg.name << ": i = " << i;
        // x_ij is the minimum-image separation: the nearest image along periodic axes.
        Vec<D> mi = x[i] - x[got[k].j];
        for (int d = 0; d < D; ++d)
          if (cfg.periodic[d]) mi[d] -= L[d] * std::round(mi[d] / L[d]);
        ASSERT_LE((got[k].xij - mi).cwiseAbs().maxCoeff(), 1e-12 * L.maxCoeff())
            << cfg.name << ": i = " << i << ", j = " << got[k].j;
        ASSERT_NEAR(got[k].r2, mi.squaredNorm(), 1e-12 * L.squaredNorm());
      }
      // Self is always a neighbour at r2 = 0.
      ASSERT_TRUE(std::any_of(got.begin(), got.end(), [&](const Found<D>& f) {
        return f.j == i && f.r2 == 0.0;
      })) << cfg.name << ": i = " << i;
      *pairs += static_cast<long>(got.size());
    }
  }
}

// A box whose sides are not multiples of the cell size, so cells are wider than requested.
// 2D: 1.0 x 0.75 -> 10 x 7 cells of 0.1; with cell 0.2: 5 x 3.
const std::array<double, 3> kLo = {-0.3, 0.1, 0.2};
const std::array<double, 3> kLength = {1.0, 0.75, 0.65};

template <int D>
void run_configs(const std::vector<Config>& configs, int n_random) {
  const Vec<D> lo = make_vec<D>(kLo);
  Vec<D> hi = lo;
  for (int d = 0; d < D; ++d) hi[d] += kLength[d];
  std::uint64_t seed = 12345;
  for (const auto& cfg : configs) {
    SCOPED_TRACE(cfg.name);
    long pairs = 0, n_points = 0;
    check_against_brute_force<D>(lo, hi, cfg, n_random, seed++, &pairs, &n_points);
    // Not trivially passing: clearly more pairs than the self pairs alone.
    EXPECT_GT(pairs, 3 * n_points * static_cast<long>(cfg.radii.size())) << cfg.name;
  }
}

std::vector<Config> configs_for(int dims) {
  const std::vector<double> radii_small = {0.1, 0.073, 0.031};
  std::vector<Config> c = {
      {"non-periodic", {false, false, false}, 0.1, radii_small},
      {"periodic x", {true, false, false}, 0.1, radii_small},
      {"periodic y", {false, true, false}, 0.1, radii_small},
      {"periodic all", {true, true, true}, 0.1, radii_small},
      // Coarse cells: 5 x 3 (x 3) cells, the fewest a periodic axis may have.
      {"periodic all, 3 cells", {true, true, true}, 0.2, {0.2, 0.17, 0.05}},
      {"non-periodic, coarse", {false, false, false}, 0.2, {0.2, 0.11}},
  };
  if (dims == 3) c.push_back({"periodic z", {false, false, true}, 0.1, radii_small});
  return c;
}

TEST(NeighbourSearch, MatchesBruteForce2D) { run_configs<2>(configs_for(2), 1500); }

TEST(NeighbourSearch, MatchesBruteForce3D) { run_configs<3>(configs_for(3), 2000); }

// Along a non-periodic axis shorter than one cell there is a single cell layer.
TEST(NeighbourSearch, AxisShorterThanOneCell) {
  const Vec<2> lo(0.0, 0.0), hi(1.0, 0.05);
  Config cfg{"thin", {true, false, false}, 0.1, {0.1, 0.04}};
  CellGrid<2> grid;
  grid.configure(lo, hi, cfg.cell, cfg.periodic);
  EXPECT_EQ(grid.cells_along(0), 20);  // two cells per radius
  EXPECT_EQ(grid.cells_along(1), 1);
  long pairs = 0, points = 0;
  check_against_brute_force<2>(lo, hi, cfg, 800, 99, &pairs, &points);
  EXPECT_GT(pairs, 3 * points);
}

// Points that have drifted outside a non-periodic box are clamped into the border cells
// and still find (and are found by) their neighbours.
TEST(NeighbourSearch, PointsOutsideTheBoxAreClamped) {
  const Vec<2> lo(0.0, 0.0), hi(1.0, 1.0);
  CellGrid<2> grid;
  grid.configure(lo, hi, 0.1, {false, false, false});
  const std::vector<Vec<2>> x = {{-0.02, 0.5}, {0.03, 0.5}, {1.04, 0.98}, {0.97, 1.01}, {0.5, 0.5}};
  grid.build(x);
  for (std::size_t i = 0; i < x.size(); ++i) {
    auto expect = brute_force<2>(x[i], 0.01, x, image_shifts<2>(hi - lo, {false, false, false}));
    auto got = grid_search<2>(grid, x[i], 0.01, x);
    sort_by_j(expect);
    sort_by_j(got);
    ASSERT_EQ(got.size(), expect.size()) << "i = " << i;
    for (std::size_t k = 0; k < got.size(); ++k) EXPECT_EQ(got[k].j, expect[k].j);
  }
  EXPECT_EQ(grid_search<2>(grid, x[0], 0.01, x).size(), 2u);  // itself and x[1]
  EXPECT_EQ(grid_search<2>(grid, x[2], 0.01, x).size(), 2u);  // itself and x[3]
}

// Minimum image across a periodic boundary: known separations.
TEST(NeighbourSearch, MinimumImageAcrossThePeriodicBoundary) {
  const Vec<2> lo(0.0, 0.0), hi(1.0, 0.5);
  CellGrid<2> grid;
  grid.configure(lo, hi, 0.1, {true, false, false});
  const std::vector<Vec<2>> x = {{0.01, 0.25}, {0.98, 0.26}, {0.5, 0.25}};
  grid.build(x);
  auto got = grid_search<2>(grid, x[0], 0.1 * 0.1, x);
  sort_by_j(got);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].j, 1u);
  EXPECT_NEAR(got[1].xij[0], 0.03, 1e-12);   // 0.01 - (0.98 - 1.0)
  EXPECT_NEAR(got[1].xij[1], -0.01, 1e-12);
  EXPECT_NEAR(got[1].r2, 0.03 * 0.03 + 0.01 * 0.01, 1e-15);
  got = grid_search<2>(grid, x[1], 0.1 * 0.1, x);
  sort_by_j(got);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].j, 0u);
  EXPECT_NEAR(got[0].xij[0], -0.03, 1e-12);
  // The same pair is not found without periodicity.
  grid.configure(lo, hi, 0.1, {false, false, false});
  grid.build(x);
  EXPECT_EQ(grid_search<2>(grid, x[0], 0.1 * 0.1, x).size(), 1u);
}

// The cell permutation is a permutation, ordered by cell.
TEST(NeighbourSearch, SortedIsAPermutationInCellOrder) {
  const Vec<3> lo(0.0, 0.0, 0.0), hi(1.0, 0.85, 0.65);  // 20 x 17 x 13 half-radius cells
  CellGrid<3> grid;
  grid.configure(lo, hi, 0.1, {true, false, true});
  EXPECT_EQ(grid.cell_count(), 20u * 17u * 13u);
  const auto x = make_cloud<3>(lo, hi, 500, 7);
  grid.build(x);
  const auto& s = grid.sorted();
  ASSERT_EQ(s.size(), x.size());
  std::vector<std::uint32_t> sorted_copy(s.begin(), s.end());
  std::sort(sorted_copy.begin(), sorted_copy.end());
  for (std::uint32_t k = 0; k < sorted_copy.size(); ++k) ASSERT_EQ(sorted_copy[k], k);
  for (std::size_t k = 1; k < s.size(); ++k)
    ASSERT_LE(grid.linear(grid.cell_of(x[s[k - 1]])), grid.linear(grid.cell_of(x[s[k]])));
}

// The counting sort's contract, which the symmetric pair loops rely on: each cell's
// particles in increasing index, marked_before() the running count of the marked ones, and
// the same order on any team (the cells are found in parallel), in a cloud in random order
// and in one reordered by cell, as the solver keeps them.
TEST(NeighbourSearch, CellsHoldTheirParticlesInIndexOrderOnEveryTeam) {
  const Vec<2> lo(0.0, 0.0), hi(1.0, 0.6);
  std::vector<Vec<2>> x = make_cloud<2>(lo, hi, 30000, 11);  // past kLightLoopMinParallel
  std::vector<std::uint8_t> marks(x.size());
  std::mt19937_64 rng(5);
  for (auto& m : marks) m = static_cast<std::uint8_t>(rng() % 3 == 0);
  for (const bool by_cell : {false, true}) {
    if (by_cell) {  // reordered as the solver's reorder_by_cell leaves the particles
      CellGrid<2> g;
      g.configure(lo, hi, 0.02, {false, false, false});
      g.build(x, marks.data());
      std::vector<Vec<2>> y;
      std::vector<std::uint8_t> m;
      for (auto i : g.sorted()) y.push_back(x[i]), m.push_back(marks[i]);
      x = y, marks = m;
      // and moved a little, so that some particles change cell
      for (auto& p : x) p[0] = std::min(p[0] + 0.003 * static_cast<double>(rng() % 2), 1.0 - 1e-9);
    }
    std::vector<CellGrid<2>> grids(4);
    for (int threads = 1; threads <= 4; ++threads) {
      CellGrid<2>& g = grids[threads - 1];
      g.configure(lo, hi, 0.02, {false, false, false});
      omp_set_num_threads(threads);
      g.build(x, marks.data());
    }
    omp_set_num_threads(1);
    const CellGrid<2>& one = grids[0];
    for (std::size_t k = 1; k < one.sorted().size(); ++k) {
      const auto a = one.sorted()[k - 1], b = one.sorted()[k];
      ASSERT_TRUE(one.cell_index(a) < one.cell_index(b) || (one.cell_index(a) == one.cell_index(b) && a < b)) << k;
    }
    std::uint32_t count = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      ASSERT_EQ(one.marked_before()[k], count) << k;
      count += marks[one.sorted()[k]];
    }
    ASSERT_EQ(one.marked_before()[x.size()], count);
    for (int t = 1; t < 4; ++t) {
      const CellGrid<2>& g = grids[t];
      // (== rather than EXPECT_EQ, which would print all 30,000)
      EXPECT_TRUE(g.sorted() == one.sorted()) << t + 1 << " threads, by cell " << by_cell;
      EXPECT_TRUE(g.rank() == one.rank()) << t + 1 << " threads";
      EXPECT_TRUE(g.marked_before() == one.marked_before()) << t + 1 << " threads";
      for (std::uint32_t c = 0; c <= one.cell_count(); ++c) ASSERT_EQ(g.cell_start(c), one.cell_start(c)) << c;
    }
  }
}

TEST(NeighbourSearch, PeriodicAxisShorterThanTwoAndAHalfRadiiThrows) {
  CellGrid<2> g2;
  // radius 0.1, two cells per radius: 0.24 -> 4 cells, fewer than the 5 the block needs.
  EXPECT_THROW(g2.configure(Vec<2>(0.0, 0.0), Vec<2>(0.24, 1.0), 0.1, {true, false, false}),
               std::invalid_argument);
  EXPECT_THROW(g2.configure(Vec<2>(0.0, 0.0), Vec<2>(1.0, 0.24), 0.1, {false, true, false}),
               std::invalid_argument);
  EXPECT_NO_THROW(g2.configure(Vec<2>(0.0, 0.0), Vec<2>(1.0, 0.26), 0.1, {false, true, false}));
  // A periodic axis shorter than one cell.
  EXPECT_THROW(g2.configure(Vec<2>(0.0, 0.0), Vec<2>(1.0, 0.05), 0.1, {false, true, false}),
               std::invalid_argument);
  // Five half-radius cells are enough; a short non-periodic axis is fine; 2D ignores periodic[2].
  EXPECT_NO_THROW(g2.configure(Vec<2>(0.0, 0.0), Vec<2>(0.26, 1.0), 0.1, {true, false, false}));
  EXPECT_EQ(g2.cells_along(0), 5);
  EXPECT_NO_THROW(g2.configure(Vec<2>(0.0, 0.0), Vec<2>(0.29, 1.0), 0.1, {false, false, false}));
  EXPECT_NO_THROW(g2.configure(Vec<2>(0.0, 0.0), Vec<2>(1.0, 1.0), 0.1, {false, false, true}));
  CellGrid<3> g3;
  EXPECT_THROW(g3.configure(Vec<3>(0.0, 0.0, 0.0), Vec<3>(1.0, 1.0, 0.24), 0.1,
                            {false, false, true}),
               std::invalid_argument);
  EXPECT_NO_THROW(g3.configure(Vec<3>(0.0, 0.0, 0.0), Vec<3>(1.0, 1.0, 0.24), 0.1,
                               {true, true, false}));
}

}  // namespace
