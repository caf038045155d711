// SlurmExecutor, following a submitted job: its event log into the store and the streams,
// its Slurm state into what a client is shown, and its end into the job's outcome.
#include <cstdio>

#include "api/status_json.hpp"
#include "server/event_log_tailer.hpp"
#include "server/event_shaping.hpp"
#include "server/slurm_executor.hpp"
#include "server/slurm_tracked.hpp"
#include "server/slurm_submission.hpp"

namespace liqsphd {

using nlohmann::json;

namespace {
// A job neither squeue nor scontrol knows for this many polls is gone from the controller
// (purged past MinJobAge, or lost with its state): decided by its log.
constexpr int kGoneAfterPolls = 3;
}  // namespace

void SlurmExecutor::tail(Tracked& t) {
  // Bounded reads: a run that wrote much since the last poll is caught up over several.
  for (int round = 0; round < 16; ++round) {
    const auto lines = t.tailer->poll();
    if (lines.empty()) return;
    std::vector<TailedEvent> events;
    const auto max_bytes = hub_.max_event_bytes();
    for (const auto& line : lines) {
      if (line.type == "end") {
        const auto j = json::parse(line.data, nullptr, false);
        if (!j.is_object() || j.value("status", "") == "suspended") continue;  // a resumed run goes on after it
        t.end_seen = true;
        t.end_status = j.value("status", "failed");
        t.end_message = j.value("message", "");
        t.end_summary = j.contains("summary") ? liqsph::api::dump(j["summary"]) : "";
        continue;  // the outcome is recorded once Slurm says the run has exited
      }
      if (line.type == "header") {
        events.push_back({"header", header_event_data(t.job.id, line.data, max_bytes), -1, line.data});
      } else if (line.type == "progress") {
        const auto j = json::parse(line.data, nullptr, false);
        if (!j.is_object()) continue;
        t.sim_time = j.value("time", t.sim_time);
        metrics_.set_solver_rate(t.job.id, j.value("particle_steps_per_second", 0.0));
        events.push_back({"progress", line.data, j.value("progress", 0), ""});
      } else if (line.type == "snapshot") {
        auto j = json::parse(line.data, nullptr, false);
        if (j.is_object()) events.push_back({"snapshot", snapshot_event_data(t.job.id, std::move(j)), -1, ""});
      } else if (line.type == "probe") {
        for (auto& data : probe_events_from_log(t.job.id, json::parse(line.data, nullptr, false), max_bytes))
          events.push_back({"probe", std::move(data), -1, ""});
      }
    }
    const auto seqs = store_.ingest_events(t.job.id, t.job.attempt, events, t.tailer->offset());
    if (!seqs) return;  // no longer running here (dismissed): nothing more to log
    for (std::size_t k = 0; k < events.size(); ++k)
      hub_.publish(t.job.id, {(*seqs)[k], events[k].type, events[k].data, t.job.attempt});
  }
}

bool SlurmExecutor::follow(Tracked& t, const std::map<std::string, slurm::JobState>& queue) {
  const Ask ask = ask_for(t.job.id);
  if (ask != Ask::None && !t.scancel_sent) {
    std::string error;
    if (slurm_.scancel(t.ref, "", error)) t.scancel_sent = true;
    else std::fprintf(stderr, "liqsphd: job %s: %s\n", t.job.id.c_str(), error.c_str());
  }
  std::optional<slurm::JobState> state;
  if (auto it = queue.find(t.ref); it != queue.end()) state = it->second;
  else state = slurm_.show_job(t.ref);
  // The log first: what the run wrote before it exited is all there once Slurm says so.
  if (ask != Ask::Dismiss) tail(t);
  if (!state) {
    if (++t.unseen_polls < kGoneAfterPolls) return false;
    conclude(t, slurm::JobState{t.ref, "", "", "", "", "", 0, 0}, true);
    return true;
  }
  t.unseen_polls = 0;
  if (slurm::is_queued(state->state) || slurm::is_active(state->state)) {
    const std::string shown = slurm::is_queued(state->state) ? "accepted" : "running";
    const std::string message = slurm::describe(*state);
    if (shown != t.shown || message != t.message) {
      store_.set_exec({{t.job.id, "slurm:" + t.ref, shown, message}});
      t.shown = shown;
      t.message = message;
    }
    return false;
  }
  conclude(t, *state, false);
  return true;
}

void SlurmExecutor::conclude(Tracked& t, const slurm::JobState& s, bool gone) {
  const Ask ask = ask_for(t.job.id);
  const auto dir = job_dir(t.job.id);
  if (ask == Ask::Dismiss) {
    // The store already says dismissed (that logged the "end"); its files go.
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    return;
  }
  const std::string where = "Slurm job " + t.ref + ": " + (gone ? "no longer known to the controller" : slurm::describe(s));
  // the job's record keeps how Slurm saw it end (sacct -j finds it by this id)
  store_.set_exec({{t.job.id, "slurm:" + t.ref, "running", gone ? "gone from the controller" : slurm::describe(s)}});
  // A result is published only from a run that exited by itself: the log's end line and
  // an exit Slurm saw as COMPLETED (or, once the controller forgot the job, the end line).
  const bool exited = gone || s.state == "COMPLETED" || s.state == "FAILED";
  if (t.end_seen && exited && !(t.end_status == "successful" && s.state == "FAILED")) {
    record_end(t, t.end_status, t.end_message, t.end_summary);
    return;
  }
  if (ask == Ask::Cancel) {
    char at[64] = "";
    if (t.sim_time >= 0) std::snprintf(at, sizeof at, " at t = %.6g s", t.sim_time);
    record_end(t, "failed", std::string("cancelled by the client") + at, t.end_summary);
    return;
  }
  std::error_code ec;
  const bool checkpoint = std::filesystem::exists(dir / "checkpoint.ckpt", ec);
  const bool resumable = config_.recovery == "resume" && checkpoint;
  if (s.state == "TIMEOUT" && !resumable) {
    record_end(t, "failed",
               "TIMEOUT: the run passed its Slurm time limit (" + where +
                   "); the limit comes from the cost estimate x slurm-time-factor, at least slurm-min-time",
               "");
    return;
  }
  if (s.state == "OUT_OF_MEMORY" || s.state == "DEADLINE") {
    record_end(t, "failed", s.state + ": " + where + (s.state == "OUT_OF_MEMORY" ? "; raise slurm-memory-factor" : ""),
               "");
    return;
  }
  // Died on the cluster (NODE_FAIL, PREEMPTED, scancel from outside, a kill on the node, or
  // an exit without its end line): run again, from the checkpoint where there is one.
  const std::string outcome = store_.interrupted(t.job.id, "interrupted on the cluster (" + where + ")" +
                                                               (resumable ? "; resuming from its checkpoint" : ""),
                                                 config_.max_interruptions);
  std::fprintf(stderr, "liqsphd: job %s: %s; %s\n", t.job.id.c_str(), where.c_str(),
               outcome == "accepted" ? "re-queued" : outcome == "failed" ? "failed (max-interruptions)" : "gone");
}

void SlurmExecutor::record_end(Tracked& t, const std::string& status, const std::string& message,
                               const std::string& summary) {
  if (!store_.finish(t.job.id, status, message, summary)) return;  // dismissed meanwhile
  std::error_code ec;
  if (status == "successful") std::filesystem::remove(job_dir(t.job.id) / "checkpoint.ckpt", ec);
  json end{{"status", status}, {"message", message}};
  if (!summary.empty()) end["summary"] = json::parse(summary, nullptr, false);
  const auto data = liqsph::api::dump(end);
  const auto seq = store_.append_event(t.job.id, t.job.attempt, "end", data);
  hub_.publish(t.job.id, {seq, "end", data, t.job.attempt});
}

}  // namespace liqsphd
