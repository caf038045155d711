#pragma once
// Everything a request handler may reach, owned in one place and built in dependency order.
#include <atomic>
#include <memory>

#include "server/config.hpp"
#include "server/disk_guard.hpp"
#include "server/event_hub.hpp"
#include "server/job_store.hpp"
#include "server/metrics.hpp"
#include "server/slurm_executor.hpp"
#include "server/workers.hpp"

namespace liqsphd {

struct Service {
  explicit Service(Config c)
      : config(std::move(c)),
        store((config.data_dir / "liqsphd.sqlite").string()),
        disk(config.data_dir, config.min_free_bytes),
        hub(config.limits.max_event_bytes),
        executor(make_executor()) {}
  Config config;
  JobStore store;
  DiskGuard disk;
  EventHub hub;
  Metrics metrics;
  std::unique_ptr<Executor> executor;
  std::atomic<bool> draining{false};  // SIGTERM received: refuse new jobs
  std::size_t orphan_job_folders = 0;  // job folders the database does not know (start-up)

 private:
  // executor = local: this daemon's worker threads; slurm: sbatch (server/executor.hpp)
  std::unique_ptr<Executor> make_executor() {
    if (config.executor == "slurm") return std::make_unique<SlurmExecutor>(config, store, hub, metrics, disk);
    return std::make_unique<WorkerPool>(config, store, hub, metrics, disk);
  }
};

}  // namespace liqsphd
