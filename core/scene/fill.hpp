#pragma once
// Fills a body's shape with particles at the case's spacing.
//
// Convention: the shape given in the case is the body's *surface*. Particles sit inside
// it on a lattice whose first row lies half a spacing behind the surface, so a fluid box
// [0, a] x [0, H] next to a wall box [-3dx, 0] x ... meets it at x = 0 with no gap and no
// overlap, exactly as in the thesis's set-ups (Figs. 3.8, 3.11).
//   box       cell-centred lattice inside the box (any dimension)
//   circle    filled: lattice points (aligned on the centre) within the radius;
//             ring:   `layers` rings at radii r - (k + 1/2) dx (2D)
//   polyline  `layers` rows at (k + 1/2) dx on the right-hand side of travel (2D);
//             convex corners are filled so a wall has no hole at its vertices
// Wall particles also carry the unit normal of the surface (pointing into the fluid) and
// their depth behind it; the wall-crossing monitor measures penetration with them.
#include <vector>

#include "core/case_spec.hpp"

namespace liqsph {

struct FilledParticle {
  Point x{};
  Point normal{};     // walls: unit outward surface normal
  double depth = 0.0; // walls: distance behind the surface, m
};

// Bounding box of a body's shape (used to tell which faces of a wall box face the fluid).
BoxShape bounding_box(const Shape& shape, int dimension);

// Whether the body holds no particle at this spacing: a box thinner than half a spacing
// along an axis, a circle of radius under half a spacing, a polyline too short. The case
// checks (api/semantic_checks.cpp) refuse such a case before it runs, with this answer:
// boxes are judged by their rows, the other shapes are filled, so call it only on a case
// within the particle cap. Throws CaseError where a body spans more than 1e9 spacings.
bool yields_no_particle(const BodySpec& body, int dimension, double spacing);

// Throws CaseError (pointing at the body) when the shape yields no particle.
// `fluid_boxes` are the bounding boxes of the fluid bodies: a wall box's surface is the
// set of its faces that have fluid on their outer side (faces normal to a periodic axis
// never are), so the deep rows of a thick floor still point up, not out of its bottom.
std::vector<FilledParticle> fill_body(const BodySpec& body, int dimension, double spacing,
                                      const std::array<bool, 3>& periodic,
                                      const std::vector<BoxShape>& fluid_boxes = {});

}  // namespace liqsph
