#pragma once
// Start-up checks of the data folder, so that the daemon either starts on a state it can
// trust or refuses with the real cause: a read-only file system or missing permission (not
// "in use by another liqsphd"), a damaged database (PRAGMA quick_check), or job folders
// whose database has gone (an empty or zero-byte liqsphd.sqlite would otherwise start as an
// empty queue and orphan every job, which a later submission could never see again).
#include <filesystem>
#include <stdexcept>

#include "server/job_store.hpp"

namespace liqsphd {

// exit_code: 3 = the folder is locked by another liqsphd, 4 = the folder or its database is
// unusable (main's documented exit codes).
class StartupError : public std::runtime_error {
 public:
  StartupError(const std::string& what, int exit_code) : std::runtime_error(what), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

// Creates the folder (and jobs/), checks it is writable, takes the one-daemon-per-folder
// lock (held until the process exits) and refuses a lost database. Before the store opens.
void prepare_data_dir(const std::filesystem::path& dir);

// After the store opened it: integrity check, and job folders the database does not know.
// Returns how many folders are orphans (the database holds jobs, but not these: a restored
// older backup, say); they are reported, not removed.
std::size_t check_database(JobStore& store, const std::filesystem::path& dir);

}  // namespace liqsphd
