// SlurmExecutor, following a submitted job: its event log into the store and the streams,
// its Slurm state into what a client is shown, and its end into the job's outcome.
#include <cstdio>
#include <fstream>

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
// A run asked to cancel (SIGUSR1) that is still running after this long is killed (scancel).
constexpr double kCancelGraceS = 30;

// The last lines of a file, for a message (a run's output when it did not start).
std::string last_lines(const std::filesystem::path& file, std::size_t max_bytes = 400) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const auto size = static_cast<std::size_t>(in.tellg());
  const auto from = size > max_bytes ? size - max_bytes : 0;
  in.seekg(static_cast<std::streamoff>(from));
  std::string text(size - from, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (auto& c : text)
    if (c == '\n') c = ' ';
  return text;
}
}  // namespace

namespace {

// A member of a logged event as a number, or `fallback` (absent, null, or not a number).
double number_or(const json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}
std::string text_or(const json& j, const char* key, const std::string& fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

// Notes a logged "end" line in `t`: a final one (not a suspend, after which a resumed run
// goes on) is the run's outcome, recorded once Slurm says the run has exited.
void note_end(SlurmExecutor::Tracked& t, const std::string& data) {
  const auto j = json::parse(data, nullptr, false);
  if (!j.is_object()) return;
  const std::string status = text_or(j, "status", "failed");
  t.end_seen = status != "suspended";
  if (!t.end_seen) return;
  t.end_status = status;
  t.end_message = text_or(j, "message", "");
  t.end_summary = j.contains("summary") ? liqsph::api::dump(j["summary"]) : "";
}

}  // namespace

void SlurmExecutor::tail(Tracked& t) {
  // Bounded reads: a run that wrote much since the last poll is caught up over several.
  for (int round = 0; round < 16; ++round) {
    const auto lines = t.tailer->poll();
    if (lines.empty()) return;
    try {
      ingest(t, lines);
    } catch (...) {
      // Nothing of this batch was stored: read it again from the stored offset next time.
      t.tailer = std::make_unique<EventLogTailer>(t.tailer_path, t.committed_offset);
      throw;
    }
  }
}

void SlurmExecutor::ingest(Tracked& t, const std::vector<EventLogTailer::Line>& lines) {
  std::vector<TailedEvent> events;
  const auto max_bytes = hub_.max_event_bytes();
  for (const auto& line : lines) {
    if (line.type == "end") {
      note_end(t, line.data);
    } else if (line.type == "header") {
      events.push_back({"header", header_event_data(t.job.id, line.data, max_bytes), -1, line.data});
    } else if (line.type == "progress") {
      const auto j = json::parse(line.data, nullptr, false);
      if (!j.is_object()) continue;
      t.sim_time = number_or(j, "time", t.sim_time);
      metrics_.set_solver_rate(t.job.id, number_or(j, "particle_steps_per_second", 0.0));
      events.push_back({"progress", line.data, static_cast<int>(number_or(j, "progress", 0)), ""});
    } else if (line.type == "snapshot") {
      auto j = json::parse(line.data, nullptr, false);
      if (j.is_object()) events.push_back({"snapshot", snapshot_event_data(t.job.id, std::move(j)), -1, ""});
    } else if (line.type == "probe") {
      for (auto& data : probe_events_from_log(t.job.id, json::parse(line.data, nullptr, false), max_bytes))
        events.push_back({"probe", std::move(data), -1, ""});
    }
  }
  const auto seqs = store_.ingest_events(t.job.id, t.job.attempt, events, t.tailer->offset());
  t.committed_offset = t.tailer->offset();
  if (!seqs) return;  // no longer running here (dismissed): nothing more to log
  t.log_seen = true;
  for (std::size_t k = 0; k < events.size(); ++k)
    hub_.publish(t.job.id, {(*seqs)[k], events[k].type, events[k].data, t.job.attempt});
  // a run that writes has started, even where squeue has not said so yet, or cannot
  if (t.shown == "accepted") show(t, "running", "RUNNING");
}

bool SlurmExecutor::rescan_end(Tracked& t) {
  // The end line may lie before the stored offset (a daemon restarted after reading it), or
  // reach a shared file system's readers late: read the whole log again for it.
  EventLogTailer whole(t.tailer_path, 0);
  for (int round = 0; round < 1000; ++round) {
    const auto lines = whole.poll(std::size_t{16} << 20);
    if (lines.empty()) break;
    for (const auto& line : lines)
      if (line.type == "end") note_end(t, line.data);
  }
  return t.end_seen;
}

bool SlurmExecutor::follow(Tracked& t, const std::map<std::string, slurm::JobState>& queue,
                           const std::map<std::string, std::string>& by_comment) {
  const Ask ask = ask_for(t.job.id);
  if (t.ref.empty()) {
    // Submitted, but sbatch's answer was lost (it timed out): Slurm may have the job anyway,
    // under its comment. Found, it is followed; not found for a few polls, it goes back to
    // the queue, to be submitted afresh.
    if (auto it = by_comment.find(slurm::job_comment(t.job.id, t.job.attempt)); it != by_comment.end()) {
      t.ref = it->second;
      show(t, "accepted", "PENDING (submitted)");
    } else {
      if (++t.unseen_polls < kGoneAfterPolls) return false;
      if (ask != Ask::Dismiss) store_.requeue(t.job.id, "Slurm did not take it (sbatch did not answer); re-queued");
      return true;
    }
  }
  std::optional<slurm::JobState> state;
  if (auto it = queue.find(t.ref); it != queue.end()) state = it->second;
  else state = slurm_.show_job(t.ref);
  if (ask != Ask::None) {
    std::string error;
    const bool active = state && slurm::is_active(state->state);
    if (ask == Ask::Cancel && active && !t.cancel_signalled) {
      // A client's cancel: liqsph stops within a step on SIGUSR1 and closes its results as
      // a cancelled run's; scancel alone would kill it with its result file unfinished.
      if (slurm_.scancel(t.ref, "USR1", error, true)) t.cancel_signalled = true, t.cancel_signalled_at = JobStore::now();
    } else if (!t.scancel_sent && (ask == Ask::Dismiss || !active ||
                                   JobStore::now() - t.cancel_signalled_at > kCancelGraceS)) {
      if (slurm_.scancel(t.ref, "", error)) t.scancel_sent = true;
    }
    if (!error.empty()) std::fprintf(stderr, "liqsphd: job %s: %s\n", t.job.id.c_str(), error.c_str());
  }
  // The log first: what the run wrote before it exited is all there once Slurm says so.
  if (ask != Ask::Dismiss) tail(t);
  if (!state) {
    if (++t.unseen_polls < kGoneAfterPolls) return false;
    return conclude(t, slurm::JobState{t.ref, "", "", "", "", "", 0, 0}, true);
  }
  if (slurm::is_queued(state->state) || slurm::is_active(state->state)) {
    t.unseen_polls = 0;
    if (ask == Ask::Dismiss) return false;  // dismissed: nothing more to show
    // a run that has written to its log has started, whatever a slow squeue says yet
    const bool queued = slurm::is_queued(state->state) && !t.log_seen;
    const std::string message = queued || slurm::is_active(state->state) ? slurm::describe(*state) : "RUNNING";
    show(t, queued ? "accepted" : "running", message);
    return false;
  }
  // squeue says how it ended, scontrol also with what exit code or signal
  if (auto detail = slurm_.show_job(t.ref); detail && detail->state == state->state) state = detail;
  return conclude(t, *state, false);
}

void SlurmExecutor::show(Tracked& t, const std::string& shown, const std::string& message) {
  if (shown == t.shown && message == t.message) return;
  store_.set_exec({{t.job.id, "slurm:" + t.ref, shown, message}});
  // the streams hear of it as of a local job's start: a status event
  const auto data = json{{"status", shown}, {"message", message}, {"attempt", t.job.attempt}}.dump();
  hub_.publish(t.job.id, {store_.append_event(t.job.id, t.job.attempt, "status", data), "status", data, t.job.attempt});
  t.shown = shown;
  t.message = message;
}

void SlurmExecutor::publish_requeue(const std::string& id, const JobStore::Requeued& r) {
  if (r.seq > 0) hub_.publish(id, {r.seq, r.type, r.data});
}

bool SlurmExecutor::conclude(Tracked& t, const slurm::JobState& s, bool gone) {
  const Ask ask = ask_for(t.job.id);
  const auto dir = job_dir(t.job.id);
  if (ask == Ask::Dismiss) {
    // The store already says dismissed (that logged the "end"); its files go.
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    return true;
  }
  const bool exited = gone || s.state == "COMPLETED" || s.state == "FAILED";
  if (!t.end_seen && exited && !rescan_end(t) && s.state == "COMPLETED" && ++t.unseen_polls < kGoneAfterPolls)
    return false;  // a clean exit wrote its end line: give a shared file system's readers a moment
  const std::string where = "Slurm job " + t.ref + ": " + (gone ? "no longer known to the controller" : slurm::describe(s));
  // the job's record keeps how Slurm saw it end (sacct -j finds it by this id)
  store_.set_exec({{t.job.id, "slurm:" + t.ref, "running", gone ? "gone from the controller" : slurm::describe(s)}});
  std::error_code gone_ec;
  std::filesystem::remove(dir / kCancelMarker, gone_ec);
  if (ask == Ask::Cancel && !(t.end_seen && t.end_status == "successful" && (gone || s.state == "COMPLETED"))) {
    // cancelled as a local job is: "cancelled by the client at t = 0.42 s", its results kept
    // (closed by the run on SIGUSR1, with its summary)
    std::string message = "cancelled by the client";
    if (t.end_seen && t.end_message.starts_with("cancelled")) message += t.end_message.substr(9);
    else if (t.sim_time >= 0) {
      char at[64];
      std::snprintf(at, sizeof at, " at t = %.6g s", t.sim_time);
      message += at;
    }
    record_end(t, "failed", message, t.end_summary);
    return true;
  }
  // A result is published only from a run that exited by itself: the log's end line and
  // an exit Slurm saw as COMPLETED (or, once the controller forgot the job, the end line).
  if (t.end_seen && exited && !(t.end_status == "successful" && s.state == "FAILED")) {
    record_end(t, t.end_status, t.end_message, t.end_summary);
    return true;
  }
  std::error_code ec;
  const bool checkpoint = std::filesystem::exists(dir / "checkpoint.ckpt", ec);
  const bool resumable = config_.recovery == "resume" && checkpoint;
  if (s.state == "TIMEOUT" && !resumable) {
    record_end(t, "failed",
               "TIMEOUT: the run passed its Slurm time limit (" + where +
                   "); the limit comes from the cost estimate x slurm-time-factor, at least slurm-min-time",
               "");
    return true;
  }
  if (s.state == "OUT_OF_MEMORY" || s.state == "DEADLINE") {
    record_end(t, "failed", s.state + ": " + where + (s.state == "OUT_OF_MEMORY" ? "; raise slurm-memory-factor" : ""),
               "");
    return true;
  }
  // Never started: the job script failed before liqsph wrote a line (a binary not found on
  // the node, a folder it cannot reach). Running it again would fail the same way.
  if (!t.log_seen && t.job.log_offset == 0 && s.state == "FAILED" && s.exit_code != 0 && s.signal == 0) {
    const auto output = last_lines(dir / "run.log");
    record_end(t, "failed",
               "the run did not start on its node (" + where + ")" + (output.empty() ? "" : ": " + output) +
                   "; check slurm-liqsph and slurm-shared-dir",
               "");
    return true;
  }
  // Died on the cluster (NODE_FAIL, PREEMPTED, scancel from outside, a kill on the node, or
  // an exit without its end line): run again, from the checkpoint where there is one.
  const auto requeued = store_.interrupted(t.job.id, "interrupted on the cluster (" + where + ")" +
                                                         (resumable ? "; resuming from its checkpoint" : ""),
                                           config_.max_interruptions);
  publish_requeue(t.job.id, requeued);
  const std::string& outcome = requeued.outcome;
  std::fprintf(stderr, "liqsphd: job %s: %s; %s\n", t.job.id.c_str(), where.c_str(),
               outcome == "accepted" ? "re-queued" : outcome == "failed" ? "failed (max-interruptions)" : "gone");
  return true;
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
