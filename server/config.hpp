#pragma once
// Daemon configuration: defaults that work out of the box (loopback, ./var, one worker),
// overridden by a config file (`key = value` lines) and then by flags (`--key value` or
// `--key=value`, the same keys). See deploy/liqsphd.conf for every key.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace liqsphd {

struct Token {
  std::string name, secret;
  bool admin = false;
};

struct Limits {
  std::size_t max_body_bytes = 1 << 20;   // a case file is a few KiB
  std::size_t max_header_bytes = 16 << 10;
  double max_particles = 500000;          // estimated from the bodies before any work
  double max_end_time = 3600;             // simulated seconds
  long max_steps = 10000000;
  // Result caps (issue 8), checked at submission. Memory: a probe record holds at most
  // (max_probe_samples + max_probes) x ~30 values ~ 5 MB; a probe costs ~77 KB of RSS in
  // its HDF5 datasets (1000 surge_front probes on tests/server/data/tiny.json: 20 -> 97 MB
  // max RSS), so the default stays under ~80 MB a job. Disk: max_result_bytes per job.
  // A real case stays far below: 500k particles x 16 values x 250 snapshots = 2e9 values.
  long max_probe_samples = 20000;          // line-probe sample points, all line probes together
  long max_probes = 1000;
  double max_snapshot_values = 2e9;        // stored values: field components x particles x snapshots
  double max_result_bytes = 17179869184.0; // 16 GiB: snapshots + probe histories, estimated
  // The neighbour grids are dense over the domain, 8 bytes a cell: 5e7 cells = 400 MB. A
  // tank of 2000 x 2000 cells (a 2D domain 1000 supports wide) needs 4e6.
  double max_grid_cells = 5e7;
  int max_streams = 64;                   // open SSE/NDJSON streams, all jobs together
  int max_queued = 1000;                  // accepted jobs waiting
  int max_study_members = 64;             // members of one study (issue 10)
  // Whole request (headers + body), and the wait for the next request on a kept-alive
  // connection: a slowloris client trickling bytes is cut off after this.
  double request_timeout_s = 10;
  std::size_t stream_queue = 256;         // events buffered per stream client
  // Bytes one stream may hold for its client (its send buffer, and as much again queued
  // from the solver); a client further behind is fed from the event log as it reads.
  std::size_t stream_buffer_bytes = 64 << 10;
  double stream_stall_timeout_s = 30;     // a stream that writes nothing for this long is closed
  std::size_t max_event_bytes = 64 << 10;  // one logged event's data; larger samples stay in the file
  // Result replies (JSON/CSV snapshots and probe histories) are written as text straight
  // from the file: one holds at most max_reply_values numbers (~20 bytes of text each, so
  // 4e6 ~ 80 MB), refused with 413 before anything is read; and the string replies being
  // written, all connections together, hold at most max_reply_bytes_in_flight (a reply over
  // 1 MiB that would pass it gets 503 busy), so stalled readers cannot pile up memory.
  double max_reply_values = 4e6;
  std::size_t max_reply_bytes_in_flight = std::size_t{256} << 20;
};

// The Slurm executor (issue 14; server/slurm_executor.hpp): `executor = slurm` submits each
// claimed job to the cluster with sbatch instead of running it in this daemon.
struct SlurmConfig {
  // Job folders go here (shared_dir/jobs/<id>): a file system every compute node and this
  // daemon see at the same path. "" = data-dir (then data-dir must be that shared).
  std::filesystem::path shared_dir;
  std::string partition, account;  // "" = the cluster's defaults
  int cpus_per_run = 1;            // --cpus-per-task, and the run's OpenMP threads
  // The liqsph binary, as the compute nodes find it; "" = the one installed beside liqsphd.
  std::string liqsph;
  std::string bin_dir;             // where sbatch, squeue, scontrol, scancel are ("" = PATH)
  int max_submitted = 100;         // liqsph jobs in Slurm's queue at once (pending or running)
  double poll_s = 2;               // squeue and the event logs are read this often
  double command_timeout_s = 60;   // one Slurm command may take this long (controller busy)
  // --time: the estimate's high wall time x time_factor + time_margin_s, at least min_time_s
  // (Slurm counts whole minutes); a case without an estimate gets default_time_s.
  // and never more than max_time_s (0 = no cap: the partition's own MaxTime still applies).
  double time_factor = 3, time_margin_s = 60, min_time_s = 300, default_time_s = 3600, max_time_s = 0;
  // --mem: the estimate's state bytes x memory_factor + 256 MiB, at least min_memory_mb.
  double memory_factor = 3;
  long min_memory_mb = 512;
};

struct Config {
  std::string address = "127.0.0.1";
  int port = 8080;
  std::string port_file;  // written with the bound port once listening (port 0 = any free)
  std::filesystem::path data_dir = "var";
  std::filesystem::path cases_dir;  // shipped cases served by /cases
  int cores = 0;                    // 0 = all the machine's cores
  int workers = 1;
  int threads_per_worker = 0;       // 0 = cores / workers
  int http_threads = 2;
  double progress_period_s = 0.5;   // progress events and lease heartbeats
  double heartbeat_s = 15;          // SSE comment heartbeat
  double lease_s = 60;
  // requeue: an interrupted job starts again at t = 0; resume: it goes on from its last
  // checkpoint (written every checkpoint_every_s, and on SIGTERM).
  std::string recovery = "requeue";
  double checkpoint_every_s = 60;
  std::string executor = "local";  // local: this daemon's workers; slurm: sbatch (SlurmConfig)
  SlurmConfig slurm;
  // Faults (issue 8). Below min_free_bytes free in the data folder no job is claimed or
  // accepted and a running one stops (failed, with the reason): 256 MiB leaves room for the
  // database to record that, and for a few snapshots in flight. A job that was running
  // max_interruptions times when the daemon died is failed, not re-queued (poison job).
  std::uint64_t min_free_bytes = 256ull << 20;
  int max_interruptions = 2;
  // How long a database write waits out a lock held by another process (a backup, an
  // operator's sqlite3) before it gives up: an HTTP request then gets 503, a job fails.
  double db_patience_s = 5;
  double worker_db_patience_s = 120;
  std::vector<Token> tokens;
  // Host names a request may address us by (issue 8: DNS rebinding). Always accepted:
  // localhost, 127.0.0.1, [::1] and `address`; "name" matches any port, "name:port" that
  // port only; "*" accepts any Host (needs tokens). Lower-cased at load.
  std::vector<std::string> allowed_hosts;
  // Origins (scheme://host[:port], lower-cased) whose pages may change state and get CORS
  // headers; a page served by one of our own hosts is same-origin and needs no entry.
  std::vector<std::string> allowed_origins;
  Limits limits;
};

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Flags win over the file named by --config. Throws ConfigError on an unknown key, a bad
// value or an inconsistent whole (workers x threads > cores, non-loopback without tokens).
Config load_config(int argc, char** argv);

// --help / -h / --version among the arguments (where a flag could stand, not as the value
// of one), so that they answer before any setting is checked: `liqsphd --port 0 --help`
// prints the usage even though the rest would start a daemon.
enum class MetaFlag { None, Help, Version };
MetaFlag find_meta_flag(int argc, char** argv);

// The usage text: synopsis, the common flags and where the full list of keys is.
const char* usage_text();

bool is_loopback(const std::string& address);
bool is_wildcard(const std::string& address);  // 0.0.0.0 or ::: every interface

}  // namespace liqsphd
