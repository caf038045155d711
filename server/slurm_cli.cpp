#include "server/slurm_cli.hpp"

#include <sstream>

namespace liqsphd::slurm {

const char* const kSqueueFormat = "%i|%T|%r|%N|%j|%k";

namespace {

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\n' || s.back() == '\r')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && s[b] == ' ') ++b;
  return s.substr(b);
}

std::string none_to_empty(const std::string& s) { return s == "(null)" || s == "(None)" ? "" : s; }

}  // namespace

std::map<std::string, JobState> parse_squeue(const std::string& out) {
  std::map<std::string, JobState> jobs;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty()) continue;
    const auto f = split(line, '|');
    if (f.size() < 5) continue;
    JobState s;
    s.id = f[0];
    s.state = f[1];
    s.reason = f[2];
    s.node = none_to_empty(f[3]);
    s.name = f[4];
    // the comment is last: it may hold '|'
    for (std::size_t k = 5; k < f.size(); ++k) s.comment += (k > 5 ? "|" : "") + f[k];
    s.comment = none_to_empty(s.comment);
    jobs[s.id] = s;
  }
  return jobs;
}

std::optional<JobState> parse_scontrol(const std::string& out, const std::string& id) {
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> kv;
    std::istringstream words(line);
    std::string w;
    while (words >> w) {
      const auto eq = w.find('=');
      if (eq != std::string::npos) kv[w.substr(0, eq)] = w.substr(eq + 1);
    }
    if (!kv.count("JobId")) continue;
    const bool task = kv.count("ArrayJobId") && kv.count("ArrayTaskId");
    const std::string this_id = task ? kv["ArrayJobId"] + "_" + kv["ArrayTaskId"] : kv["JobId"];
    if (this_id != id && kv["JobId"] != id) continue;
    JobState s;
    s.id = this_id;
    s.state = kv["JobState"];
    s.reason = kv["Reason"];
    s.node = none_to_empty(kv["NodeList"]);
    s.name = kv["JobName"];
    s.comment = none_to_empty(kv["Comment"]);
    const auto& ec = kv["ExitCode"];
    if (const auto colon = ec.find(':'); colon != std::string::npos) {
      try {
        s.exit_code = std::stoi(ec.substr(0, colon));
        s.signal = std::stoi(ec.substr(colon + 1));
      } catch (const std::exception&) {
      }
    }
    return s;
  }
  return std::nullopt;
}

std::string parse_sbatch_id(const std::string& out) {
  const std::string line = trim(out.substr(0, out.find('\n')));
  const std::string id = line.substr(0, line.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) return "";
  return id;
}

bool is_queued(const std::string& state) {
  return state == "PENDING" || state == "REQUEUED" || state == "REQUEUE_HOLD" || state == "REQUEUE_FED" ||
         state == "RESV_DEL_HOLD";
}

bool is_active(const std::string& state) {
  return state == "RUNNING" || state == "COMPLETING" || state == "CONFIGURING" || state == "SUSPENDED" ||
         state == "STOPPED" || state == "SIGNALING" || state == "RESIZING" || state == "STAGE_OUT";
}

std::string describe(const JobState& s) {
  if (is_queued(s.state)) return s.reason.empty() || s.reason == "None" ? s.state : s.state + " (" + s.reason + ")";
  if (is_active(s.state)) return s.node.empty() ? s.state : s.state + " on " + s.node;
  if (s.state == "FAILED" && (s.exit_code != 0 || s.signal != 0))
    return "FAILED (exit " + std::to_string(s.exit_code) + (s.signal ? ", signal " + std::to_string(s.signal) : "") +
           (s.node.empty() ? "" : ", on " + s.node) + ")";
  if (!s.reason.empty() && s.reason != "None") return s.state + " (" + s.reason + ")";
  return s.state;
}

std::optional<std::string> Commands::sbatch(const std::vector<std::string>& args, std::string& error) const {
  std::vector<std::string> argv{tool("sbatch"), "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto r = run_command(argv, timeout_s_);
  if (!r.ok()) {
    error = r.why("sbatch");
    return std::nullopt;
  }
  auto id = parse_sbatch_id(r.out);
  if (id.empty()) {
    error = "sbatch answered '" + trim(r.out) + "', not a job id";
    return std::nullopt;
  }
  return id;
}

std::optional<std::map<std::string, JobState>> Commands::squeue(std::string& error) const {
  const auto r = run_command({tool("squeue"), "-h", "-r", "-t", "all", "--me", "-o", kSqueueFormat}, timeout_s_);
  if (!r.ok()) {
    error = r.why("squeue");
    return std::nullopt;
  }
  return parse_squeue(r.out);
}

std::optional<JobState> Commands::show_job(const std::string& id) const {
  const auto r = run_command({tool("scontrol"), "-o", "show", "job", id}, timeout_s_);
  if (!r.ok()) return std::nullopt;  // "Invalid job id specified": the controller forgot it
  return parse_scontrol(r.out, id);
}

bool Commands::scancel(const std::string& id, const std::string& signal, std::string& error, bool batch_only) const {
  std::vector<std::string> argv{tool("scancel")};
  if (batch_only) argv.push_back("--batch");
  if (!signal.empty()) argv.push_back("--signal=" + signal);
  argv.push_back(id);
  const auto r = run_command(argv, timeout_s_);
  if (!r.ok()) error = r.why("scancel");
  return r.ok();
}

}  // namespace liqsphd::slurm
