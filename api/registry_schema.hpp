#pragma once
// The case schema's members that come from core's registries (issue 13 §3), written into the
// schema as the file gives it:
//  - definitions/rheology: the model enum, each model's parameter block (type, bounds,
//    default, description with its unit) and, per model, which members it requires and which
//    it admits (core/rheology/models.def and each model's file);
//  - physics.walls.treatment: the enum and what each treatment is (core/boundary/treatments.def).
// schemas/case.schema.json holds what no registry declares (the blocks models share:
// yield_stress, regularisation, recovery); so a new model or treatment edits neither api/ nor
// schemas/. case_schema_text() and case_schema_json() are the completed schema, which
// GET /schemas/case serves.
#include <nlohmann/json.hpp>

namespace liqsph::api::detail {

// Completes `schema` (the file as written). Throws std::logic_error when two models declare
// one parameter name differently, or the file lacks a member this writes into.
void complete_schema_from_registries(nlohmann::ordered_json& schema);

}  // namespace liqsph::api::detail
