#include "core/scene/fill.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "core/error.hpp"
#include "core/sim/cancel.hpp"

namespace liqsph {
namespace {

// Rows along one axis or segment. Compared as a double first: a count past int (which the
// api's particle estimate refuses long before) is a CaseError, never a wrapped int.
int cells(double length, double dx) {
  const double n = std::round(length / dx);
  if (!(n <= 1e9)) throw CaseError("/spacing", "a body spans more than 1e9 particle spacings");
  return std::max(0, static_cast<int>(n));
}

void fill_box(const BoxShape& b, int dim, double dx, const std::array<bool, 3>& periodic,
              const std::vector<BoxShape>& fluid_boxes, std::vector<FilledParticle>& out) {
  // exposed[d][0]: the face at min[d] has fluid below it; exposed[d][1]: above max[d].
  bool exposed[3][2] = {};
  bool any = false;
  for (int d = 0; d < dim; ++d) {
    if (periodic[d]) continue;
    for (const auto& f : fluid_boxes) {
      if (f.min[d] < b.min[d]) exposed[d][0] = true;
      if (f.max[d] > b.max[d]) exposed[d][1] = true;
    }
    any = any || exposed[d][0] || exposed[d][1];
  }
  if (!any)
    for (int d = 0; d < dim; ++d) exposed[d][0] = exposed[d][1] = !periodic[d];
  std::array<int, 3> n{1, 1, 1};
  std::array<double, 3> step{0, 0, 0};
  for (int d = 0; d < dim; ++d) {
    n[d] = cells(b.max[d] - b.min[d], dx);
    step[d] = n[d] > 0 ? (b.max[d] - b.min[d]) / n[d] : 0.0;
  }
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j) {
      poll_cancel();  // once a row
      for (int i = 0; i < n[0]; ++i) {
        FilledParticle p;
        const int idx[3] = {i, j, k};
        for (int d = 0; d < dim; ++d) p.x[d] = b.min[d] + (idx[d] + 0.5) * step[d];
        // Nearest surface face; ties go to the higher axis, so the corner particles of a
        // floor slab take the floor's normal.
        double best = 1e300;
        for (int d = 0; d < dim; ++d) {
          const double lo = p.x[d] - b.min[d], hi = b.max[d] - p.x[d];
          if (exposed[d][0] && lo <= best) { best = lo; p.normal = {}; p.normal[d] = -1.0; }
          if (exposed[d][1] && hi <= best) { best = hi; p.normal = {}; p.normal[d] = 1.0; }
        }
        p.depth = best < 1e300 ? best : 0.5 * dx;
        out.push_back(p);
      }
    }
}

void fill_circle(const CircleShape& c, int layers, double dx, std::vector<FilledParticle>& out) {
  if (c.filled) {
    const int n = cells(c.radius, dx) + 1;
    for (int j = -n; j <= n; ++j) {
      poll_cancel();  // once a row
      for (int i = -n; i <= n; ++i) {
        const double x = i * dx, y = j * dx, r = std::hypot(x, y);
        if (r > c.radius - 0.5 * dx + 1e-12 * dx) continue;
        FilledParticle p;
        p.x = {c.center[0] + x, c.center[1] + y, 0.0};
        if (r > 0) p.normal = {x / r, y / r, 0.0};
        else p.normal = {0.0, 0.0, 0.0};  // the centre has no surface direction: no wall
                                          // crossing can be judged against it
        p.depth = c.radius - r;
        out.push_back(p);
      }
    }
    return;
  }
  for (int k = 0; k < layers; ++k) {
    poll_cancel();  // once a ring
    const double r = c.radius - (k + 0.5) * dx;
    if (r <= 0) break;
    const int n = std::max(3, cells(2.0 * std::numbers::pi * r, dx));
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * std::numbers::pi * i / n;
      FilledParticle p;
      p.x = {c.center[0] + r * std::cos(t), c.center[1] + r * std::sin(t), 0.0};
      p.normal = {std::cos(t), std::sin(t), 0.0};
      p.depth = (k + 0.5) * dx;
      out.push_back(p);
    }
  }
}

void fill_polyline(const PolylineShape& pl, int layers, double dx, std::vector<FilledParticle>& out) {
  std::vector<Point> pts = pl.points;
  if (pl.closed && pts.size() > 2) pts.push_back(pts.front());
  const std::size_t segs = pts.size() - 1;
  auto dir = [&](std::size_t s) {
    const double ex = pts[s + 1][0] - pts[s][0], ey = pts[s + 1][1] - pts[s][1];
    const double len = std::hypot(ex, ey);
    return std::array<double, 3>{ex / len, ey / len, len};
  };
  const bool closed_path = pl.closed && pl.points.size() > 2;
  // Where the path turns right, the next segment's rows would overlap this one's inside the
  // corner (two particles in one place at a right angle): a row particle that lies in the
  // band of rows of the segment before it (a turn to the right) is left out, so the corner
  // belongs to the earlier segment alone.
  auto in_band_of = [&](std::size_t s, double x, double y) {
    const auto [tx, ty, len] = dir(s);
    if (!(len > 0)) return false;
    const double px = x - pts[s][0], py = y - pts[s][1];
    const double along = px * tx + py * ty, off = px * ty - py * tx;  // off: to the right
    const double tol = 1e-9 * dx;
    return along > -tol && along < len + tol && off > tol && off < layers * dx - tol;
  };
  for (std::size_t s = 0; s < segs; ++s) {
    const auto [tx, ty, len] = dir(s);
    if (!(len > 0)) continue;
    const double rx = ty, ry = -tx;  // right-hand normal: where the wall material is
    const int n = std::max(1, cells(len, dx));
    // the segment before this one, when the path turns right from it into this one
    std::optional<std::size_t> before;
    if (s > 0 || closed_path) {
      const std::size_t b = s > 0 ? s - 1 : segs - 1;
      const auto [bx, by, blen] = dir(b);
      if (blen > 0 && bx * ty - by * tx < -1e-9) before = b;
    }
    for (int k = 0; k < layers; ++k) {
      poll_cancel();  // once a row
      for (int i = 0; i < n; ++i) {
        const double a = (i + 0.5) * len / n, off = (k + 0.5) * dx;
        const double px = pts[s][0] + a * tx + off * rx, py = pts[s][1] + a * ty + off * ry;
        if (before && in_band_of(*before, px, py)) continue;
        FilledParticle p;
        p.x = {px, py, 0.0};
        p.normal = {-rx, -ry, 0.0};
        p.depth = off;
        out.push_back(p);
      }
    }
    // Corner at the end of this segment: when the path turns left, the right-hand rows of
    // the two segments leave a wedge open; fill it with the rows' intersections.
    // (On a closed path the last segment's end is the first vertex, followed by segment 0.)
    const bool has_next = s + 1 < segs || closed_path;
    if (!has_next) continue;
    const auto [ux, uy, len2] = dir((s + 1) % segs);
    if (!(len2 > 0) || tx * uy - ty * ux <= 1e-9) continue;
    const double sx = uy, sy = -ux;
    for (int a = 0; a < layers; ++a) {
      poll_cancel();  // once a row of the wedge
      for (int b = 0; b < layers; ++b) {
        FilledParticle p;
        const double oa = (a + 0.5) * dx, ob = (b + 0.5) * dx;
        p.x = {pts[s + 1][0] + oa * rx + ob * sx, pts[s + 1][1] + oa * ry + ob * sy, 0.0};
        const double nx = -(rx + sx), ny = -(ry + sy), nn = std::hypot(nx, ny);
        p.normal = {nx / nn, ny / nn, 0.0};
        p.depth = std::min(oa, ob);
        out.push_back(p);
      }
    }
  }
}

}  // namespace

BoxShape bounding_box(const Shape& shape, int dimension) {
  if (const auto* b = std::get_if<BoxShape>(&shape)) return *b;
  BoxShape box;
  if (const auto* c = std::get_if<CircleShape>(&shape)) {
    for (int d = 0; d < 2; ++d) {
      box.min[d] = c->center[d] - c->radius;
      box.max[d] = c->center[d] + c->radius;
    }
    return box;
  }
  const auto& pts = std::get<PolylineShape>(shape).points;
  for (int d = 0; d < dimension; ++d) {
    box.min[d] = box.max[d] = pts.empty() ? 0.0 : pts[0][d];
    for (const auto& p : pts) {
      box.min[d] = std::min(box.min[d], p[d]);
      box.max[d] = std::max(box.max[d], p[d]);
    }
  }
  return box;
}

bool yields_no_particle(const BodySpec& body, int dimension, double spacing) {
  if (const auto* b = std::get_if<BoxShape>(&body.shape)) {  // fill_box's rows
    for (int d = 0; d < dimension; ++d)
      if (cells(b->max[d] - b->min[d], spacing) == 0) return true;
    return false;
  }
  std::vector<FilledParticle> out;
  if (const auto* c = std::get_if<CircleShape>(&body.shape)) fill_circle(*c, body.layers, spacing, out);
  else fill_polyline(std::get<PolylineShape>(body.shape), body.layers, spacing, out);
  return out.empty();
}

std::vector<FilledParticle> fill_body(const BodySpec& body, int dimension, double spacing,
                                      const std::array<bool, 3>& periodic,
                                      const std::vector<BoxShape>& fluid_boxes) {
  std::vector<FilledParticle> out;
  if (const auto* b = std::get_if<BoxShape>(&body.shape))
    fill_box(*b, dimension, spacing, periodic, fluid_boxes, out);
  else if (const auto* c = std::get_if<CircleShape>(&body.shape)) fill_circle(*c, body.layers, spacing, out);
  else fill_polyline(std::get<PolylineShape>(body.shape), body.layers, spacing, out);
  if (out.empty())
    throw CaseError(body.json_pointer, "body '" + body.name + "' is smaller than one particle spacing");
  return out;
}

}  // namespace liqsph
