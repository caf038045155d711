#include "api/scene_size.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <variant>

#include "core/boundary/lennard_jones.hpp"
#include "core/kernels/kernels.hpp"

namespace liqsph::api::detail {

// All in doubles, never cast to an integer: a spacing of 5e-324 or a radius of 1e300 gives
// +inf (or NaN, treated the same by the callers' !(n <= cap)), not a wrapped-around count.
// The counts follow core/scene/fill.cpp: rows rounded per axis or segment, and a
// layers x layers wedge at every left turn of a polyline (a right turn's overlap, which
// fill.cpp leaves out, is counted: an estimate errs on the high side).
double estimate_particles(const BodySpec& body, int dimension, double spacing) {
  const double layers = std::max(1, body.layers);
  if (const auto* box = std::get_if<BoxShape>(&body.shape)) {
    double n = 1;
    for (int d = 0; d < dimension; ++d) n *= std::round(std::max(0.0, box->max[d] - box->min[d]) / spacing);
    return n;
  }
  if (const auto* c = std::get_if<CircleShape>(&body.shape)) {
    if (c->filled) return std::numbers::pi * (c->radius / spacing) * (c->radius / spacing);
    return std::max(3.0, 2 * std::numbers::pi * c->radius / spacing) * layers;
  }
  const auto& line = std::get<PolylineShape>(body.shape);
  std::vector<Point> pts = line.points;
  if (line.closed && pts.size() > 2) pts.push_back(pts.front());
  double n = 0;
  const std::size_t segs = pts.empty() ? 0 : pts.size() - 1;
  auto dir = [&](std::size_t s) {
    const double ex = pts[s + 1][0] - pts[s][0], ey = pts[s + 1][1] - pts[s][1];
    const double len = std::hypot(ex, ey);
    return std::array<double, 3>{ex / len, ey / len, len};
  };
  for (std::size_t s = 0; s < segs; ++s) {
    const auto [tx, ty, len] = dir(s);
    if (!(len > 0)) continue;
    n += std::max(1.0, std::round(len / spacing)) * layers;
    if (s + 1 >= segs && !(line.closed && line.points.size() > 2)) continue;
    const auto [ux, uy, len2] = dir((s + 1) % segs);
    if (len2 > 0 && tx * uy - ty * ux > 1e-9) n += layers * layers;
  }
  return n;
}

double estimate_grid_cells(const CaseSpec& spec) {
  // core/neighbours/cell_grid.hpp: 2 cells per search radius along each axis; the wall
  // grid's radius is max(Lennard-Jones cut-off or dx, 1.5 dx).
  auto cells = [&](double radius) {
    double n = 1;
    for (int d = 0; d < spec.dimension; ++d)
      n *= std::max(1.0, std::floor((spec.domain_max[d] - spec.domain_min[d]) * 2 / radius));
    return n;
  };
  const double h = spec.smoothing_ratio * spec.spacing;
  double n = cells(kernels::kernel_support(spec.kernel) * h);
  const bool walls = std::any_of(spec.bodies.begin(), spec.bodies.end(),
                                 [](const BodySpec& b) { return b.kind == BodyKind::Wall; });
  if (walls) {
    const double r0 = lennard_jones_cutoff(spec.walls, spec.spacing);
    n += cells(std::max(r0, kWallPassReach * spec.spacing));
  }
  return n;
}

std::string approx_count(double n) {
  if (!(n <= 1e18)) return "more than 1e18";
  return "about " + std::to_string(std::llround(n));
}

}  // namespace liqsph::api::detail
