#pragma once
// A spacing ladder that keeps the geometry (issue 10 §1, the "refine" axis of a study).
//
// The member's spacing is the base's divided by ratio^k, snapped so that every fluid box
// and every periodic length of the domain stays a whole number of spacings (when the
// base's are). Box walls keep their number of rows, with the face that touches a
// fluid box fixed; polyline and ring walls keep their layer counts. Probe positions stay
// where the base put them. A Lennard-Jones cut-off given in metres scales with the spacing
// (it is one spacing by Monaghan's convention). The domain is grown only where the thicker coarse walls would
// leave it. A fixed time step scales as spacing^q: q = 1 (acoustic CFL, dt ~ h) or 2
// (viscous bound, dt ~ h^2, Morris et al. 1997); "auto" takes 2 when the base's dt is at
// least half the viscous bound 0.125 h^2 / nu of its most viscous material. An adaptive
// time step is left alone.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/case_spec.hpp"

namespace liqsph::api {

struct RefinedCase {
  nlohmann::json doc;
  double spacing = 0.0;
  int time_step_exponent = 1;       // the q used (0 when the time step is adaptive)
  std::vector<std::string> notes;   // adjustments a user should know of
};

// `base_doc` is a valid case and `base` its parsed spec; `target_factor` the wanted
// spacing over the base's (< 1: finer); `exponent` 1, 2 or 0 (auto).
RefinedCase refine_case(const nlohmann::json& base_doc, const CaseSpec& base, double target_factor, int exponent);

}  // namespace liqsph::api
