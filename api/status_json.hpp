#pragma once
// Core run types -> JSON, the one wire format for the service's status documents, event
// stream and probe histories (the CLI prints the same facts as text).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/validation_error.hpp"
#include "core/results.hpp"
#include "core/sim/run.hpp"

namespace liqsph::api {


// 0..100 from simulated time over end time (steps are capped separately, time is what a
// user waits for).
int progress_percent(const Progress& p);

// {time, end_time, dt, step, elapsed_s, eta_s, particle_steps_per_second, progress,
//  monitors: {max_density_deviation, max_speed, ...}}; units in the names' docs (SI).
nlohmann::json progress_json(const Progress& p);

// {outcome, reason, monitor, value, limit, time, steps, wall_seconds,
//  particle_steps_per_second, peak_density_deviation, peak_speed, settling,
//  modules: [{name, seconds, calls}]}
// What set the steps' sizes: {"limited_by": "CFL", "steps": {"fixed": 0, "CFL": 812, ...}}.
nlohmann::json time_step_json(const TimeStepReport& r);
nlohmann::json summary_json(const RunSummary& s);

// {case_name, dimension, fluid_particles, wall_particles, spacing, smoothing_length,
//  modules: [...], probes: [{name, kind, quantities: [{name, unit, width}]}]}
nlohmann::json header_json(const RunHeader& h);

// {samples: [{probe: NAME, time, values: {QUANTITY: number | [numbers]}}]}
nlohmann::json probe_samples_json(const RunHeader& h, const std::vector<ProbeSample>& samples);

// {index, time, step, fields: [{name, unit, components}]} for a "snapshot" event.
nlohmann::json snapshot_json(const SnapshotView& snap, std::size_t index);

// [{pointer, rule, message}]
nlohmann::json violations_json(const std::vector<Violation>& violations);

// dump() that never throws on invalid UTF-8 (it substitutes U+FFFD): anything a client
// sent may end up in a document we answer with.
std::string dump(const nlohmann::json& j, int indent = -1);

}  // namespace liqsph::api
