#pragma once
// Errors of a run against the references the code provides (issue 10 §2): each one a number
// computed from what the run recorded, with the case telling the reference's parameters
// (plate positions from the fluid body, the driving force from gravity, the wall speed from
// the moving wall). Used by the study quantities (core/studies/quantity.hpp).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/case_spec.hpp"
#include "core/results.hpp"

namespace liqsph::studies {

enum class Reference { None, Poiseuille, Hydrostatic, MartinMoyce, BinghamPoiseuille, Couette, InfiniteSlope };

const char* reference_name(Reference r);
// The reference named `name` ("poiseuille", ...); nullopt for an unknown name.
std::optional<Reference> reference_from_name(const std::string& name);

// What a reference error compares, in words (for tables and result files).
std::string reference_description(Reference r);

// Why the case cannot have this reference ("'couette' needs a moving wall"), or empty.
std::string reference_unavailable(Reference r, const CaseSpec& spec);

// References computed from a snapshot: all but MartinMoyce. NaN where the snapshot lacks a
// field the reference needs (position, kind, velocity or pressure).
bool reference_uses_snapshot(Reference r);
double snapshot_reference_error(Reference r, const CaseSpec& spec, const SnapshotView& snap);

// The RMS of the surge front X = x/H against Martin & Moyce's Tables 3.3-3.4 at the tabulated
// times the (t, x) samples reach; NaN with fewer than 2 samples or none in range.
double martin_moyce_rms(const CaseSpec& spec, const std::vector<std::pair<double, double>>& front);

}  // namespace liqsph::studies
