#include "server/study_state.hpp"

#include "core/io/results_replay.hpp"
#include "core/studies/quantity.hpp"
#include "server/job_json.hpp"

namespace liqsphd {

using nlohmann::json;
namespace api = liqsph::api;

StudyState study_state(Service& svc, const StudyRow& row, const std::string& base) {
  StudyState st;
  const json doc = json::parse(row.study_json);
  st.study = api::parse_study(doc, {}, {static_cast<std::size_t>(1) << 20});  // base stored inline
  const api::Study& study = st.study;
  const auto members = svc.store.study_members(row.id);
  st.members = static_cast<int>(members.size());
  json& list = st.list;
  std::vector<api::MemberResult>& rows = st.rows;
  std::map<std::string, int>& count = st.count;
  for (const auto& m : members) {
    const JobRow& job = m.job;
    ++count[shown_status(job)];
    list.push_back({{"member", m.member},
                    {"jobID", job.id},
                    {"status", shown_status(job)},
                    {"progress", job.progress},
                    {"axis_values", json::parse(m.axis_values_json)},
                    {"links", json::array({{{"href", base + "/jobs/" + job.id}, {"rel", "monitor"},
                                            {"type", "application/json"}}})}});
    if (job.status != "successful" && job.status != "failed") continue;
    if (job.summary_json.empty() || m.member < 0 || static_cast<std::size_t>(m.member) >= study.members.size()) continue;
    const json summary = json::parse(job.summary_json);
    const json header = job.header_json.empty() ? json::object() : json::parse(job.header_json);
    const api::StudyMember& spec_member = study.members[static_cast<std::size_t>(m.member)];
    liqsph::studies::QuantityRecorder recorder(spec_member.spec, study.quantities);
    const auto why = liqsph::io::replay_results(svc.executor->job_dir(job.id) / "results.h5", recorder);
    api::MemberResult r;
    r.index = spec_member.index;
    r.axis_values = spec_member.axis_values;
    r.outcome = summary.value("outcome", std::string("failed"));
    r.reason = why.empty() ? summary.value("reason", std::string()) : why;
    r.particles = header.value("fluid_particles", std::size_t{0});
    r.steps = summary.value("steps", 0L);
    r.time = summary.value("time", 0.0);
    r.wall_seconds = summary.value("wall_seconds", 0.0);
    r.cpu_seconds = summary.contains("cpu_seconds") && summary["cpu_seconds"].is_number() ? summary["cpu_seconds"].get<double>()
                                                                                          : -1.0;  // (an older summary: null)
    // the particle state the estimate measured at submission (the workers share one process,
    // so a peak resident set per job is not to be had)
    if (const json est = job.estimate_json.empty() ? json() : json::parse(job.estimate_json, nullptr, false);
        est.is_object() && est.contains("memory") && est["memory"].value("state_bytes", 0.0) > 0)
      r.state_memory_mb = est["memory"]["state_bytes"].get<double>() / 1e6;
    r.mean_dt = r.steps > 0 ? r.time / static_cast<double>(r.steps) : 0.0;
    r.dt_bound = summary.contains("time_step") ? summary["time_step"].value("limited_by", std::string()) : std::string();
    r.particle_steps_per_second = summary.value("particle_steps_per_second", 0.0);
    r.quantities = why.empty() ? recorder.values() : std::vector<std::optional<double>>(study.quantities.size());
    rows.push_back(std::move(r));
  }
  return st;
}

}  // namespace liqsphd
