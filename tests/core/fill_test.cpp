// fill_body: particle counts and positions for boxes, polylines and circles, and the wall
// normals and depths that the wall-crossing monitor relies on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <tuple>
#include <vector>

#include "core/error.hpp"
#include "core/scene/fill.hpp"

using namespace liqsph;

namespace {

constexpr double pi = std::numbers::pi;

BodySpec wall(Shape shape, int layers = 1) {
  BodySpec b;
  b.name = "wall";
  b.kind = BodyKind::Wall;
  b.shape = std::move(shape);
  b.layers = layers;
  b.json_pointer = "/bodies/1";
  return b;
}

BoxShape box(Point min, Point max) { return BoxShape{min, max}; }

constexpr std::array<bool, 3> kNoPeriodic = {false, false, false};

// Positions rounded to a lattice of 1e-9, to compare sets of positions exactly.
using Key = std::tuple<long long, long long, long long>;
Key key(const Point& p) {
  return {std::llround(p[0] * 1e9), std::llround(p[1] * 1e9), std::llround(p[2] * 1e9)};
}
std::set<Key> keys(const std::vector<FilledParticle>& ps) {
  std::set<Key> s;
  for (const auto& p : ps) s.insert(key(p.x));
  return s;
}

double min_pair_distance(const std::vector<FilledParticle>& ps) {
  double best = 1e300;
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (std::size_t j = i + 1; j < ps.size(); ++j)
      best = std::min(best, std::hypot(ps[i].x[0] - ps[j].x[0], ps[i].x[1] - ps[j].x[1],
                                       ps[i].x[2] - ps[j].x[2]));
  return best;
}

void expect_normal(const FilledParticle& p, double nx, double ny, double nz = 0.0) {
  EXPECT_NEAR(p.normal[0], nx, 1e-12) << "at (" << p.x[0] << ", " << p.x[1] << ", " << p.x[2] << ")";
  EXPECT_NEAR(p.normal[1], ny, 1e-12) << "at (" << p.x[0] << ", " << p.x[1] << ", " << p.x[2] << ")";
  EXPECT_NEAR(p.normal[2], nz, 1e-12) << "at (" << p.x[0] << ", " << p.x[1] << ", " << p.x[2] << ")";
}

// ---------------------------------------------------------------------------------------
// Boxes
// ---------------------------------------------------------------------------------------

TEST(FillBox, CellCentredLattice2D) {
  const double dx = 0.01;
  BodySpec b = wall(box({0.0, 0.0, 0.0}, {0.2, 0.1, 0.0}));
  b.kind = BodyKind::Fluid;
  const auto ps = fill_body(b, 2, dx, kNoPeriodic);
  ASSERT_EQ(ps.size(), 20u * 10u);
  std::set<Key> expected;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 20; ++i) expected.insert(key({(i + 0.5) * dx, (j + 0.5) * dx, 0.0}));
  EXPECT_EQ(keys(ps), expected);
  for (const auto& p : ps) EXPECT_EQ(p.x[2], 0.0);
}

TEST(FillBox, CellCentredLattice3D) {
  const double dx = 0.02;
  const auto ps = fill_body(wall(box({-0.1, 0.0, 0.3}, {0.1, 0.1, 0.36})), 3, dx, kNoPeriodic);
  ASSERT_EQ(ps.size(), 10u * 5u * 3u);
  std::set<Key> expected;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 10; ++i)
        expected.insert(key({-0.1 + (i + 0.5) * dx, (j + 0.5) * dx, 0.3 + (k + 0.5) * dx}));
  EXPECT_EQ(keys(ps), expected);
}

// A side that is not a whole number of spacings gets the nearest whole number of cells,
// stretched to fit, so the first row still sits half a (cell) spacing inside the surface.
TEST(FillBox, NonIntegerSideStretchesTheCells) {
  const double dx = 0.01;
  const auto ps = fill_body(wall(box({0.0, 0.0, 0.0}, {0.1049, 0.0951, 0.0})), 2, dx, kNoPeriodic);
  ASSERT_EQ(ps.size(), 10u * 10u);
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& p : ps) {
    xmin = std::min(xmin, p.x[0]);
    xmax = std::max(xmax, p.x[0]);
    ymin = std::min(ymin, p.x[1]);
    ymax = std::max(ymax, p.x[1]);
  }
  EXPECT_NEAR(xmin, 0.5 * 0.01049, 1e-15);
  EXPECT_NEAR(0.1049 - xmax, 0.5 * 0.01049, 1e-15);
  EXPECT_NEAR(ymin, 0.5 * 0.00951, 1e-15);
  EXPECT_NEAR(0.0951 - ymax, 0.5 * 0.00951, 1e-15);
}

// A fluid box and a wall box that share a face meet with one spacing between the rows.
TEST(FillBox, AdjacentBoxesMeetWithoutGapOrOverlap) {
  const double dx = 0.01;
  BodySpec fluid = wall(box({0.0, 0.0, 0.0}, {0.1, 0.1, 0.0}));
  fluid.kind = BodyKind::Fluid;
  const auto f = fill_body(fluid, 2, dx, kNoPeriodic);
  const auto w = fill_body(wall(box({-0.03, 0.0, 0.0}, {0.0, 0.1, 0.0})), 2, dx, kNoPeriodic,
                           {box({0.0, 0.0, 0.0}, {0.1, 0.1, 0.0})});
  std::vector<FilledParticle> all = f;
  all.insert(all.end(), w.begin(), w.end());
  EXPECT_EQ(keys(all).size(), all.size());
  EXPECT_NEAR(min_pair_distance(all), dx, 1e-12);
  double wall_xmax = -1e300, fluid_xmin = 1e300;
  for (const auto& p : w) wall_xmax = std::max(wall_xmax, p.x[0]);
  for (const auto& p : f) fluid_xmin = std::min(fluid_xmin, p.x[0]);
  EXPECT_NEAR(wall_xmax, -0.5 * dx, 1e-15);
  EXPECT_NEAR(fluid_xmin, 0.5 * dx, 1e-15);
}

// A thick floor below a fluid box: every row's normal points up into the fluid (the deep
// rows included) and the depth is the distance below the floor's top face.
TEST(FillBox, FloorNormalsPointIntoTheFluid) {
  const double dx = 0.01;
  const BoxShape floor = box({-0.03, -0.03, 0.0}, {0.23, 0.0, 0.0});
  const BoxShape fluid = box({0.0, 0.0, 0.0}, {0.2, 0.1, 0.0});
  const auto ps = fill_body(wall(floor), 2, dx, kNoPeriodic, {fluid});
  ASSERT_EQ(ps.size(), 26u * 3u);
  std::set<long long> depths;
  for (const auto& p : ps) {
    expect_normal(p, 0.0, 1.0);
    EXPECT_NEAR(p.depth, -p.x[1], 1e-12);
    depths.insert(std::llround(p.depth / dx * 10));
  }
  EXPECT_EQ(depths, (std::set<long long>{5, 15, 25}));

  // Without the fluid boxes every face counts as surface: the bottom row points down and
  // the ends of the middle row sideways, outwards. This is what fluid_boxes is for. (Rows
  // and columns where two faces are equally near are left out: ties are round-off.)
  const auto bare = fill_body(wall(floor), 2, dx, kNoPeriodic);
  ASSERT_EQ(bare.size(), ps.size());
  int down = 0, left = 0, right = 0;
  for (const auto& p : bare) {
    const bool end_column = p.x[0] < -0.02 || p.x[0] > 0.22;
    if (p.x[1] < -0.02 && !end_column) {
      expect_normal(p, 0.0, -1.0);
      ++down;
    }
    if (p.x[1] > -0.02 && p.x[1] < -0.01 && end_column) {
      expect_normal(p, p.x[0] < 0 ? -1.0 : 1.0, 0.0);
      (p.x[0] < 0 ? left : right)++;
    }
  }
  EXPECT_EQ(down, 24);
  EXPECT_EQ(left, 1);
  EXPECT_EQ(right, 1);
}

// A side wall left of the fluid: normals +x; a 3D floor: normals +z.
TEST(FillBox, SideWallAndFloor3D) {
  const double dx = 0.01;
  const auto side = fill_body(wall(box({-0.03, -0.03, 0.0}, {0.0, 0.2, 0.0})), 2, dx, kNoPeriodic,
                              {box({0.0, 0.0, 0.0}, {0.1, 0.1, 0.0})});
  ASSERT_EQ(side.size(), 3u * 23u);
  for (const auto& p : side) {
    expect_normal(p, 1.0, 0.0);
    EXPECT_NEAR(p.depth, -p.x[0], 1e-12);
  }
  const auto floor3 = fill_body(wall(box({0.0, 0.0, -0.02}, {0.05, 0.04, 0.0})), 3, dx, kNoPeriodic,
                                {box({0.0, 0.0, 0.0}, {0.05, 0.04, 0.1})});
  ASSERT_EQ(floor3.size(), 5u * 4u * 2u);
  for (const auto& p : floor3) {
    expect_normal(p, 0.0, 0.0, 1.0);
    EXPECT_NEAR(p.depth, -p.x[2], 1e-12);
  }
}

// Faces normal to a periodic axis are never surface, even with fluid beyond them.
TEST(FillBox, PeriodicAxesExcludedFromNormals) {
  const double dx = 0.01;
  const BoxShape floor = box({0.0, -0.03, 0.0}, {0.2, 0.0, 0.0});
  const BoxShape wide_fluid = box({-0.1, 0.0, 0.0}, {0.3, 0.1, 0.0});
  // Not periodic: fluid beyond both ends makes the end faces surface too (seen in the end
  // columns of the two deeper rows, which are nearer the ends than the top).
  int sideways = 0;
  for (const auto& p : fill_body(wall(floor), 2, dx, kNoPeriodic, {wide_fluid}))
    if (p.x[1] < -0.01 && (p.x[0] < 0.01 || p.x[0] > 0.19)) {
      expect_normal(p, p.x[0] < 0.1 ? -1.0 : 1.0, 0.0);
      ++sideways;
    }
  EXPECT_EQ(sideways, 4);
  // Periodic in x: only +y remains.
  for (const auto& p : fill_body(wall(floor), 2, dx, {true, false, false}, {wide_fluid}))
    expect_normal(p, 0.0, 1.0);
  // Periodic in x and no fluid boxes: the top and bottom faces only (the middle row is
  // equally near both, so only its axis is checked).
  for (const auto& p : fill_body(wall(floor), 2, dx, {true, false, false})) {
    EXPECT_EQ(p.normal[0], 0.0);
    EXPECT_EQ(std::abs(p.normal[1]), 1.0);
    if (p.x[1] < -0.02) {
      EXPECT_EQ(p.normal[1], -1.0);
    }
    if (p.x[1] > -0.01) {
      EXPECT_EQ(p.normal[1], 1.0);
    }
  }
}

TEST(FillBox, SmallerThanOneSpacingThrows) {
  try {
    fill_body(wall(box({0.0, 0.0, 0.0}, {0.004, 0.1, 0.0})), 2, 0.01, kNoPeriodic);
    FAIL() << "expected CaseError";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.where(), "/bodies/1");
    EXPECT_NE(std::string(e.what()).find("wall"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------
// Polylines
// ---------------------------------------------------------------------------------------

// Rows sit on the right-hand side of travel at (k + 1/2) dx, one particle per cell along
// the segment; the normal points to the left (into the fluid).
TEST(FillPolyline, RightHandSidePlacement) {
  const double dx = 0.1;
  const auto right = fill_body(wall(PolylineShape{{{0, 0, 0}, {1, 0, 0}}, false}, 2), 2, dx,
                               kNoPeriodic);
  ASSERT_EQ(right.size(), 20u);
  std::set<Key> expected;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 10; ++i) expected.insert(key({(i + 0.5) * dx, -(k + 0.5) * dx, 0.0}));
  EXPECT_EQ(keys(right), expected);
  for (const auto& p : right) {
    expect_normal(p, 0.0, 1.0);
    EXPECT_NEAR(p.depth, -p.x[1], 1e-12);
  }
  // Travelling the other way puts the rows above the line.
  const auto left = fill_body(wall(PolylineShape{{{1, 0, 0}, {0, 0, 0}}, false}, 2), 2, dx,
                              kNoPeriodic);
  ASSERT_EQ(left.size(), 20u);
  for (const auto& p : left) {
    EXPECT_GT(p.x[1], 0.0);
    expect_normal(p, 0.0, -1.0);
  }
}

// A sloped segment (3-4-5): 5 cells of 0.1 along it, rows offset along the right normal.
TEST(FillPolyline, SlopedSegment) {
  const double dx = 0.1;
  const auto ps = fill_body(wall(PolylineShape{{{0, 0, 0}, {0.3, 0.4, 0}}, false}, 1), 2, dx,
                            kNoPeriodic);
  ASSERT_EQ(ps.size(), 5u);
  std::set<Key> expected;
  for (int i = 0; i < 5; ++i)
    expected.insert(key({(i + 0.5) * 0.06 + 0.05 * 0.8, (i + 0.5) * 0.08 - 0.05 * 0.6, 0.0}));
  EXPECT_EQ(keys(ps), expected);
  for (const auto& p : ps) expect_normal(p, -0.8, 0.6);
}

// A segment that is not a whole number of spacings: nearest whole count, evenly spread.
TEST(FillPolyline, NonIntegerSegmentLength) {
  const auto ps = fill_body(wall(PolylineShape{{{0, 0, 0}, {0.93, 0, 0}}, false}, 1), 2, 0.1,
                            kNoPeriodic);
  ASSERT_EQ(ps.size(), 9u);
  std::vector<double> xs;
  for (const auto& p : ps) xs.push_back(p.x[0]);
  std::sort(xs.begin(), xs.end());
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(xs[i], (i + 0.5) * 0.93 / 9, 1e-12);
}

// The L of a tank corner, travelled down the left wall and along the floor: the path turns
// left, the rows leave a wedge outside the corner, and the corner block fills it. Together
// they make one hole-free, overlap-free lattice.
TEST(FillPolyline, LShapedWallCornerFill) {
  const double dx = 0.1;
  const int layers = 3;
  const auto ps = fill_body(
      wall(PolylineShape{{{0, 1, 0}, {0, 0, 0}, {1, 0, 0}}, false}, layers), 2, dx, kNoPeriodic);
  ASSERT_EQ(ps.size(), static_cast<std::size_t>(layers * (10 + 10) + layers * layers));
  std::set<Key> expected;
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < 10; ++i) {
      expected.insert(key({-(k + 0.5) * dx, (i + 0.5) * dx, 0.0}));  // left wall
      expected.insert(key({(i + 0.5) * dx, -(k + 0.5) * dx, 0.0}));  // floor
    }
  for (int a = 0; a < layers; ++a)
    for (int b = 0; b < layers; ++b) expected.insert(key({-(a + 0.5) * dx, -(b + 0.5) * dx, 0.0}));
  EXPECT_EQ(keys(ps), expected);
  EXPECT_NEAR(min_pair_distance(ps), dx, 1e-12);
  const double s = 1.0 / std::sqrt(2.0);
  int corner = 0;
  for (const auto& p : ps) {
    if (p.x[0] < 0 && p.x[1] < 0) {
      expect_normal(p, s, s);
      EXPECT_NEAR(p.depth, std::min(-p.x[0], -p.x[1]), 1e-12);
      ++corner;
    } else if (p.x[0] < 0) {
      expect_normal(p, 1.0, 0.0);
      EXPECT_NEAR(p.depth, -p.x[0], 1e-12);
    } else {
      expect_normal(p, 0.0, 1.0);
      EXPECT_NEAR(p.depth, -p.x[1], 1e-12);
    }
  }
  EXPECT_EQ(corner, layers * layers);
}

// A path that turns right (issue 13 §1's gap): the rows of the second segment would fill the
// inner corner a second time. The corner belongs to the first segment alone: no two
// particles share a place, and the count is the two bands less their overlap.
TEST(FillPolyline, RightTurnLeavesNoOverlapInTheInnerCorner) {
  const double dx = 0.1;
  const int layers = 3;
  // along +x, then down -y: the wall (on the right) lies below the first leg and left of
  // the second, so both bands cover [0.7, 1] x [-0.3, 0]
  const auto ps = fill_body(
      wall(PolylineShape{{{0, 0, 0}, {1, 0, 0}, {1, -1, 0}}, false}, layers), 2, dx, kNoPeriodic);
  EXPECT_EQ(keys(ps).size(), ps.size());
  EXPECT_NEAR(min_pair_distance(ps), dx, 1e-12);
  EXPECT_EQ(ps.size(), static_cast<std::size_t>(layers * 10 + layers * 10 - layers * layers));
  // a closed tank travelled clockwise (walls inside it) turns right at every vertex
  const auto inside = fill_body(
      wall(PolylineShape{{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, true}, 2), 2, dx, kNoPeriodic);
  EXPECT_EQ(keys(inside).size(), inside.size());
  EXPECT_NEAR(min_pair_distance(inside), dx, 1e-12);
  EXPECT_EQ(inside.size(), static_cast<std::size_t>(4 * 2 * 10 - 4 * 2 * 2));
}

// A closed tank, travelled counter-clockwise so the wall lies outside: all four vertices
// are left turns and all four get their corner block, the closing vertex included.
TEST(FillPolyline, ClosedPolylineFillsEveryCorner) {
  const double dx = 0.1;
  const int layers = 2;
  const auto ps = fill_body(
      wall(PolylineShape{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, true}, layers), 2, dx,
      kNoPeriodic);
  EXPECT_EQ(ps.size(), static_cast<std::size_t>(4 * layers * 10 + 4 * layers * layers));
  EXPECT_EQ(keys(ps).size(), ps.size());
  for (const Point c : {Point{0, 0, 0}, Point{1, 0, 0}, Point{1, 1, 0}, Point{0, 1, 0}}) {
    const double sx = c[0] == 0 ? -1.0 : 1.0, sy = c[1] == 0 ? -1.0 : 1.0;
    // The particle diagonally outside each vertex.
    const Key k = key({c[0] + sx * 0.5 * dx, c[1] + sy * 0.5 * dx, 0.0});
    EXPECT_TRUE(keys(ps).count(k)) << "no corner particle at vertex (" << c[0] << ", " << c[1] << ")";
  }
  // Every normal points into the tank.
  for (const auto& p : ps) {
    const double cx = 0.5 - p.x[0], cy = 0.5 - p.x[1];
    EXPECT_GT(p.normal[0] * cx + p.normal[1] * cy, 0.0);
  }
}

// ---------------------------------------------------------------------------------------
// Circles
// ---------------------------------------------------------------------------------------

// Ring k has radius r - (k + 1/2) dx and round(2 pi r_k / dx) particles, normals outward.
TEST(FillCircle, RingCounts) {
  const double dx = 0.1;
  const auto ps = fill_body(wall(CircleShape{{0.2, -0.3, 0.0}, 1.0, false}, 2), 2, dx, kNoPeriodic);
  // 2 pi 0.95 / 0.1 = 59.7 -> 60; 2 pi 0.85 / 0.1 = 53.4 -> 53.
  ASSERT_EQ(ps.size(), 60u + 53u);
  int outer = 0, inner = 0;
  for (const auto& p : ps) {
    const double rx = p.x[0] - 0.2, ry = p.x[1] + 0.3, r = std::hypot(rx, ry);
    if (std::abs(r - 0.95) < 1e-12) {
      ++outer;
      EXPECT_NEAR(p.depth, 0.05, 1e-12);
    } else if (std::abs(r - 0.85) < 1e-12) {
      ++inner;
      EXPECT_NEAR(p.depth, 0.15, 1e-12);
    } else {
      ADD_FAILURE() << "particle at radius " << r;
    }
    expect_normal(p, rx / r, ry / r);
  }
  EXPECT_EQ(outer, 60);
  EXPECT_EQ(inner, 53);
  // Neighbours along the outer ring are the closest pairs (rings are dx apart at t = 0).
  EXPECT_NEAR(min_pair_distance(ps), 2.0 * 0.95 * std::sin(pi / 60), 1e-12);
}

// Rings stop when the radius runs out; a ring has at least 3 particles.
TEST(FillCircle, RingsStopAtTheCentre) {
  const auto ps = fill_body(wall(CircleShape{{0, 0, 0}, 0.15, false}, 5), 2, 0.1, kNoPeriodic);
  // r = 0.1 (6 particles); r = 0 stops the rings.
  EXPECT_EQ(ps.size(), 6u);
  const auto tiny = fill_body(wall(CircleShape{{0, 0, 0}, 0.06, false}, 1), 2, 0.1, kNoPeriodic);
  EXPECT_EQ(tiny.size(), 3u);  // r = 0.01: round(0.63) = 1, raised to 3
}

// Filled: the lattice points, aligned on the centre, within radius - dx/2 (Gauss's circle
// problem: 81 lattice points within 5, 317 within 10, both counting points on the circle).
TEST(FillCircle, FilledDisk) {
  const double dx = 0.02;
  const Point c = {0.3, -0.2, 0.0};
  for (const auto& [radius_cells, count] : {std::pair{5.5, 81u}, std::pair{10.5, 317u}}) {
    const double R = radius_cells * dx;
    BodySpec b = wall(CircleShape{c, R, true});
    b.kind = BodyKind::Fluid;
    const auto ps = fill_body(b, 2, dx, kNoPeriodic);
    EXPECT_EQ(ps.size(), count) << "R = " << radius_cells << " dx";
    EXPECT_EQ(keys(ps).size(), ps.size());
    for (const auto& p : ps) {
      const double ix = (p.x[0] - c[0]) / dx, iy = (p.x[1] - c[1]) / dx;
      EXPECT_NEAR(ix, std::round(ix), 1e-9);
      EXPECT_NEAR(iy, std::round(iy), 1e-9);
      const double r = std::hypot(p.x[0] - c[0], p.x[1] - c[1]);
      EXPECT_LE(r, R - 0.5 * dx + 1e-12);
      EXPECT_NEAR(p.depth, R - r, 1e-12);
      if (r > 0) expect_normal(p, (p.x[0] - c[0]) / r, (p.x[1] - c[1]) / r);
    }
  }
}

TEST(FillCircle, TooSmallThrows) {
  EXPECT_THROW(fill_body(wall(CircleShape{{0, 0, 0}, 0.004, true}), 2, 0.01, kNoPeriodic),
               CaseError);
}

TEST(Fill, BoundingBox) {
  const BoxShape c = bounding_box(CircleShape{{0.5, -1.0, 0.0}, 0.25, true}, 2);
  EXPECT_EQ(c.min[0], 0.25);
  EXPECT_EQ(c.max[0], 0.75);
  EXPECT_EQ(c.min[1], -1.25);
  EXPECT_EQ(c.max[1], -0.75);
  const BoxShape p = bounding_box(PolylineShape{{{0, 0.3, 0}, {0, 0, 0}, {1.0, -0.1, 0}}, false}, 2);
  EXPECT_EQ(p.min[0], 0.0);
  EXPECT_EQ(p.max[0], 1.0);
  EXPECT_EQ(p.min[1], -0.1);
  EXPECT_EQ(p.max[1], 0.3);
  const BoxShape b = bounding_box(box({1, 2, 3}, {4, 5, 6}), 3);
  EXPECT_EQ(b.min[2], 3.0);
  EXPECT_EQ(b.max[2], 6.0);
}

}  // namespace
