#pragma once
// How claimed jobs are run (issue 14 §1): the seam between the queue of record (JobStore,
// the API, events and results, which clients see) and what runs the solver. The one
// executor today is the local worker pool (server/workers.hpp: threads of this daemon). A
// cluster executor (Slurm: sbatch, squeue, scancel) is to implement the same calls, so that
// nothing above it changes for clients.
#include <cstddef>
#include <filesystem>
#include <string>

namespace liqsphd {

class Executor {
 public:
  virtual ~Executor() = default;

  // Crash recovery, before any claim: jobs left 'running' by a daemon that died are taken up
  // again (re-queued, found again, or failed as poison jobs). Returns false while it is
  // still pending (the database cannot take the write yet); nothing is claimed until then.
  virtual bool recover_interrupted() = 0;
  // Begins claiming and running jobs.
  virtual void start() = 0;
  // A job was submitted.
  virtual void wake() = 0;
  // Asks a running job to stop because it was dismissed (its files go); false when this
  // executor does not run it.
  virtual bool dismiss(const std::string& job_id) = 0;
  // Asks a running job to stop and end as failed, "cancelled by the client", keeping its
  // results; a job claimed but not yet started is stopped as it starts.
  virtual void cancel(const std::string& job_id) = 0;
  // Stops claiming, asks every running job to stop and go back to the queue, and returns
  // once none runs.
  virtual void drain() = 0;
  // Jobs running now.
  virtual std::size_t running() const = 0;
  // The folder of a job's files (results, checkpoint).
  virtual std::filesystem::path job_dir(const std::string& id) const = 0;
  // "local", "slurm": for /health.
  virtual const char* name() const = 0;
  // Why this executor cannot hand out work now ("" = it can): /health says it.
  virtual std::string problem() const { return ""; }
};

}  // namespace liqsphd
