#include "server/config.hpp"

#include "core/sim/openmp_runtime.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <stdexcept>

namespace liqsphd {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

long to_long(const std::string& key, const std::string& v, long lo, long hi) {
  try {
    std::size_t used = 0;
    const long x = std::stol(v, &used);
    if (used != v.size() || x < lo || x > hi) throw std::out_of_range(v);
    return x;
  } catch (const std::exception&) {
    throw ConfigError(key + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got '" + v + "'");
  }
}

double to_double(const std::string& key, const std::string& v, double lo, double hi) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used != v.size() || !(x >= lo && x <= hi)) throw std::out_of_range(v);
    return x;
  } catch (const std::exception&) {
    throw ConfigError(key + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got '" + v + "'");
  }
}

// name:secret[:admin]
Token to_token(const std::string& v) {
  const auto a = v.find(':');
  if (a == std::string::npos || a == 0) throw ConfigError("token: expected NAME:SECRET[:admin]");
  Token t;
  t.name = v.substr(0, a);
  t.secret = v.substr(a + 1);
  if (t.secret.size() > 6 && t.secret.ends_with(":admin")) {
    t.secret.resize(t.secret.size() - 6);
    t.admin = true;
  }
  if (t.secret.size() < 8) throw ConfigError("token " + t.name + ": the secret needs at least 8 characters");
  return t;
}

std::vector<std::string> comma_list(const std::string& v) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= v.size()) {
    const auto comma = std::min(v.find(',', at), v.size());
    std::string item = trim(v.substr(at, comma - at));
    for (auto& ch : item) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (!item.empty()) out.push_back(item);
    at = comma + 1;
  }
  return out;
}

// allowed-hosts: host or host:port (IPv6 in brackets; a bare IPv6 literal gets them), or *.
std::vector<std::string> to_hosts(const std::string& v) {
  auto hosts = comma_list(v);
  for (auto& h : hosts) {
    if (h == "*") continue;
    if (h.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789.-:[]") != std::string::npos)
      throw ConfigError("allowed-hosts: '" + h + "' is not a host name, host:port or *");
    if (h.front() != '[' && std::count(h.begin(), h.end(), ':') > 1) h = "[" + h + "]";
  }
  return hosts;
}

// allowed-origins: http(s)://host[:port] as a browser writes an Origin (no path, no *).
std::vector<std::string> to_origins(const std::string& v) {
  auto origins = comma_list(v);
  for (auto& o : origins) {
    while (o.ends_with('/')) o.pop_back();
    const auto rest = o.starts_with("http://") ? o.substr(7) : o.starts_with("https://") ? o.substr(8) : "";
    if (rest.empty() || rest.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789.-:[]") != std::string::npos)
      throw ConfigError("allowed-origins: '" + o + "' is not an origin like https://host[:port] (no path, no *)");
  }
  return origins;
}

void apply_slurm(SlurmConfig& s, const std::string& key, const std::string& v) {
  if (key == "slurm-shared-dir") s.shared_dir = v;
  else if (key == "slurm-partition") s.partition = v;
  else if (key == "slurm-account") s.account = v;
  else if (key == "slurm-cpus-per-run") s.cpus_per_run = static_cast<int>(to_long(key, v, 1, 4096));
  else if (key == "slurm-liqsph") s.liqsph = v;
  else if (key == "slurm-bin-dir") s.bin_dir = v;
  else if (key == "slurm-max-submitted") s.max_submitted = static_cast<int>(to_long(key, v, 1, 1000000));
  else if (key == "slurm-poll") s.poll_s = to_double(key, v, 0.1, 3600);
  else if (key == "slurm-command-timeout") s.command_timeout_s = to_double(key, v, 1, 3600);
  else if (key == "slurm-time-factor") s.time_factor = to_double(key, v, 1, 1000);
  else if (key == "slurm-time-margin") s.time_margin_s = to_double(key, v, 0, 1e8);
  else if (key == "slurm-max-time") s.max_time_s = to_double(key, v, 0, 1e8);
  else if (key == "slurm-min-time") s.min_time_s = to_double(key, v, 1, 1e8);
  else if (key == "slurm-default-time") s.default_time_s = to_double(key, v, 1, 1e8);
  else if (key == "slurm-memory-factor") s.memory_factor = to_double(key, v, 1, 1000);
  else if (key == "slurm-min-memory-mb") s.min_memory_mb = to_long(key, v, 1, 1L << 30);
  else throw ConfigError("unknown setting '" + key + "'");
  // names the shell and Slurm see as they are: no quoting games in them
  if ((key == "slurm-partition" || key == "slurm-account") &&
      v.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.,") != std::string::npos)
    throw ConfigError(key + ": '" + v + "' is not a Slurm partition or account name");
}

void apply(Config& c, const std::string& key, const std::string& v) {
  auto& L = c.limits;
  if (key == "address") c.address = v;
  else if (key == "port") c.port = static_cast<int>(to_long(key, v, 0, 65535));
  else if (key == "port-file") c.port_file = v;
  else if (key == "data-dir") c.data_dir = v;
  else if (key == "cases-dir") c.cases_dir = v;
  else if (key == "cores") c.cores = static_cast<int>(to_long(key, v, 0, 4096));
  else if (key == "workers") c.workers = static_cast<int>(to_long(key, v, 1, 256));
  else if (key == "threads-per-worker") c.threads_per_worker = static_cast<int>(to_long(key, v, 0, 4096));
  else if (key == "http-threads") c.http_threads = static_cast<int>(to_long(key, v, 1, 64));
  else if (key == "progress-period") c.progress_period_s = to_double(key, v, 0.01, 60);
  else if (key == "heartbeat") c.heartbeat_s = to_double(key, v, 0.05, 3600);
  else if (key == "lease") c.lease_s = to_double(key, v, 1, 86400);
  else if (key == "checkpoint-every") c.checkpoint_every_s = to_double(key, v, 0, 86400);
  else if (key == "recovery") {
    if (v != "requeue" && v != "resume") throw ConfigError("recovery: expected requeue or resume");
    c.recovery = v;
  } else if (key == "min-free-bytes") c.min_free_bytes = static_cast<std::uint64_t>(to_long(key, v, 0, 1L << 50));
  else if (key == "max-interruptions") c.max_interruptions = static_cast<int>(to_long(key, v, 1, 1000));
  else if (key == "db-patience") c.db_patience_s = to_double(key, v, 0.1, 3600);
  else if (key == "worker-db-patience") c.worker_db_patience_s = to_double(key, v, 0.1, 86400);
  else if (key == "executor") {
    if (v != "local" && v != "slurm") throw ConfigError("executor: expected local or slurm");
    c.executor = v;
  } else if (key.starts_with("slurm-")) apply_slurm(c.slurm, key, v);
  else if (key == "token") c.tokens.push_back(to_token(v));
  else if (key == "allowed-hosts") c.allowed_hosts = to_hosts(v);
  else if (key == "allowed-origins") c.allowed_origins = to_origins(v);
  else if (key == "max-body-bytes") L.max_body_bytes = static_cast<std::size_t>(to_long(key, v, 1024, 1L << 30));
  else if (key == "max-header-bytes") L.max_header_bytes = static_cast<std::size_t>(to_long(key, v, 1024, 1 << 20));
  else if (key == "max-particles") L.max_particles = to_double(key, v, 1, 1e9);
  else if (key == "max-end-time") L.max_end_time = to_double(key, v, 1e-6, 1e9);
  else if (key == "max-steps") L.max_steps = to_long(key, v, 1, 1L << 40);
  else if (key == "max-probe-samples") L.max_probe_samples = to_long(key, v, 2, 1000000);
  else if (key == "max-probes") L.max_probes = to_long(key, v, 0, 10000);
  else if (key == "max-snapshot-values") L.max_snapshot_values = to_double(key, v, 1, 1e13);
  else if (key == "max-result-bytes") L.max_result_bytes = to_double(key, v, 1024, 1e15);
  else if (key == "max-grid-cells") L.max_grid_cells = to_double(key, v, 1, 2147483647.0);
  else if (key == "max-streams") L.max_streams = static_cast<int>(to_long(key, v, 0, 100000));
  else if (key == "max-queued") L.max_queued = static_cast<int>(to_long(key, v, 1, 10000000));
  else if (key == "max-study-members") L.max_study_members = static_cast<int>(to_long(key, v, 1, 100000));
  else if (key == "request-timeout") L.request_timeout_s = to_double(key, v, 0.1, 3600);
  else if (key == "stream-queue") L.stream_queue = static_cast<std::size_t>(to_long(key, v, 2, 1 << 20));
  else if (key == "stream-buffer-bytes") L.stream_buffer_bytes = static_cast<std::size_t>(to_long(key, v, 1024, 1L << 30));
  else if (key == "stream-stall-timeout") L.stream_stall_timeout_s = to_double(key, v, 0.1, 86400);
  else if (key == "max-event-bytes") L.max_event_bytes = static_cast<std::size_t>(to_long(key, v, 1024, 1L << 30));
  else if (key == "max-reply-values") L.max_reply_values = to_double(key, v, 1, 1e12);
  else if (key == "max-reply-bytes-in-flight")
    L.max_reply_bytes_in_flight = static_cast<std::size_t>(to_long(key, v, 1, 1L << 50));
  else throw ConfigError("unknown setting '" + key + "'");
}

void read_file(Config& c, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read config file " + path);
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw ConfigError(path + ":" + std::to_string(no) + ": expected key = value");
    try {
      apply(c, trim(line.substr(0, eq)), trim(line.substr(eq + 1)));
    } catch (const ConfigError& e) {
      throw ConfigError(path + ":" + std::to_string(no) + ": " + e.what());
    }
  }
}

}  // namespace

bool is_wildcard(const std::string& a) {
  return a == "0.0.0.0" || a == "::" || a == "[::]" || a == "0:0:0:0:0:0:0:0" || a.empty();
}

bool is_loopback(const std::string& a) {
  return a == "127.0.0.1" || a == "::1" || a == "localhost" || a.starts_with("127.");
}

MetaFlag find_meta_flag(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return MetaFlag::Help;
    if (a == "--version") return MetaFlag::Version;
    // `--key value`: skip the value, which may legitimately be any text (a token secret).
    if (a.starts_with("--") && a.find('=') == std::string::npos) ++i;
  }
  return MetaFlag::None;
}

const char* usage_text() {
  return "usage: liqsphd [--config FILE] [--KEY VALUE | --KEY=VALUE ...]\n"
         "       liqsphd --help | -h | --version\n"
         "\n"
         "The liqsph simulation service: HTTP API (OGC API - Processes), SQLite job queue,\n"
         "workers running SPH cases, live SSE/NDJSON streams. Every KEY is also a line\n"
         "`KEY = VALUE` of the config file; flags win over the file. Common keys:\n"
         "  --address ADDR            listen address (127.0.0.1; off loopback needs a token)\n"
         "  --port N                  TCP port (8080; 0 = any free port)\n"
         "  --port-file FILE          write the bound port here once listening\n"
         "  --data-dir DIR            database and job folders (var)\n"
         "  --cases-dir DIR           shipped cases served by GET /cases\n"
         "  --cores N                 cores the workers may use (0 = all this process may run on)\n"
         "  --workers N               jobs run at once (1)\n"
         "  --threads-per-worker N    OpenMP threads per job (0 = cores / workers);\n"
         "                            workers x threads-per-worker never exceeds cores\n"
         "  --token NAME:SECRET[:admin]  require bearer tokens (repeatable)\n"
         "  --recovery requeue|resume after a crash, start interrupted jobs again or resume\n"
         "  --executor local|slurm    run jobs in this daemon (local) or submit them to Slurm\n"
         "                            (slurm-* keys: deploy/liqsphd.conf, deploy/SLURM.md)\n"
         "deploy/liqsphd.conf lists every key with its default and meaning.\n"
         "Idle OpenMP threads spin 1000 times, then sleep (GOMP_SPINCOUNT=1000), unless the\n"
         "environment sets OMP_WAIT_POLICY or GOMP_SPINCOUNT.\n"
         "exit codes: 0 clean drain (SIGTERM/SIGINT) or --help/--version, 2 bad configuration,\n"
         "            3 data directory in use by another liqsphd, 4 data directory or database\n"
         "            unusable, 1 anything else\n";
}

Config load_config(int argc, char** argv) {
  std::vector<std::pair<std::string, std::string>> flags;
  std::string file;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (!a.starts_with("--")) throw ConfigError("unexpected argument '" + a + "'");
    a = a.substr(2);
    std::string v;
    if (const auto eq = a.find('='); eq != std::string::npos) {
      v = a.substr(eq + 1);
      a = a.substr(0, eq);
    } else if (i + 1 < argc) {
      v = argv[++i];
    } else {
      throw ConfigError("--" + a + " needs a value");
    }
    if (a == "config") file = v;
    else flags.emplace_back(a, v);
  }
  Config c;
  if (!file.empty()) read_file(c, file);
  for (const auto& [k, v] : flags) apply(c, k, v);

  // The cores this process may use (taskset, a container's cpuset), not the machine's.
  if (c.cores == 0) c.cores = liqsph::available_cores();
  // With Slurm the runs take slurm-cpus-per-run each on the cluster's nodes, not this host's
  // cores; the estimates are made at that count.
  if (c.executor == "slurm") c.threads_per_worker = c.slurm.cpus_per_run;
  if (c.threads_per_worker == 0) c.threads_per_worker = std::max(1, c.cores / c.workers);
  if (c.executor == "local" && c.workers * c.threads_per_worker > c.cores)
    throw ConfigError("workers x threads-per-worker = " + std::to_string(c.workers * c.threads_per_worker) +
                      " exceeds cores = " + std::to_string(c.cores));
  if (!is_loopback(c.address) && c.tokens.empty())
    throw ConfigError("listening on " + c.address + " (not loopback) requires at least one token");
  // On a wildcard address no Host can be derived from `address`: name them, or every
  // request would be refused with 421.
  if (is_wildcard(c.address) && c.allowed_hosts.empty())
    throw ConfigError("listening on " + c.address + " (every interface) requires allowed-hosts: the names clients "
                      "use to reach this server (e.g. allowed-hosts = sph.example.org)");
  if (std::find(c.allowed_hosts.begin(), c.allowed_hosts.end(), "*") != c.allowed_hosts.end() && c.tokens.empty())
    throw ConfigError("allowed-hosts = * without tokens would let any web page reach this server (DNS rebinding)");
  return c;
}

}  // namespace liqsphd
