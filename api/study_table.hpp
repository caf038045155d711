#pragma once
// What a study returns (issue 10 §2-§3): one row per finished member (its cost and its
// quantities), and per quantity the convergence analysis (observed order, Richardson value,
// GCI, the Pareto front of error against wall time and the predicted next level), as JSON
// and CSV. The same table serves the CLI and the service.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/study_spec.hpp"
#include "core/results.hpp"

namespace liqsph::api {

struct MemberResult {
  std::size_t index = 0;
  nlohmann::json axis_values;
  std::string outcome;   // "completed", "unstable", "cancelled", "failed"
  std::string reason;
  std::size_t particles = 0;  // fluid
  long steps = 0;
  double time = 0.0;          // simulated, s
  double wall_seconds = 0.0;
  double cpu_seconds = -1.0;     // the run's OpenMP team (RunSummary::cpu_seconds); < 0: not known
  double state_memory_mb = -1.0;  // the member's particle state (core/studies/scene_estimate.hpp:
                                  // particle arrays, cell grid), its own also through the daemon; < 0: not known
  double peak_memory_mb = -1.0;  // the process's peak resident set so far (members run one after
                                 // another, so it bounds each member's); < 0: not measured
  double mean_dt = 0.0;
  std::string dt_bound;       // what set most steps: "fixed", "CFL", "force", "viscous", "dt_max" (step_limit_name)
  double particle_steps_per_second = 0.0;
  std::vector<std::optional<double>> quantities;  // in the study's order
};

// The row of one member from its run's summary and the quantities its recorder gave.
MemberResult member_result(const StudyMember& member, const RunSummary& summary, std::size_t fluid_particles,
                           double cpu_seconds, double peak_memory_mb,
                           const std::vector<std::optional<double>>& quantities, bool adaptive_dt);

// The table and its analysis. Errors: a reference quantity is its own error; any other
// quantity's error is |value - Richardson value| where the refine axis gives three or more
// completed levels (for each combination of the other axes' values).
nlohmann::json study_table_json(const Study& study, const std::vector<MemberResult>& rows);

// One line per member, the axes and quantities as columns (RFC 4180 quoting).
std::string study_table_csv(const Study& study, const std::vector<MemberResult>& rows);

// A plain-text table for a terminal, then the analysis in words.
std::string study_table_text(const Study& study, const nlohmann::json& table);

}  // namespace liqsph::api
