#pragma once
// A stored job as OGC API - Processes statusInfo, plus this service's live run facts
// (simulated time, step, dt, particle-steps/s, ETA, monitors), the compiled modules and
// their timings, and the failure reason.
#include <nlohmann/json.hpp>

#include "server/job_store.hpp"

namespace liqsphd {

nlohmann::json status_info(const JobRow& row, const std::string& base);

bool is_terminal(const std::string& status);  // successful | failed | dismissed
// The status a client is shown: a job handed to a cluster that still queues it is accepted.
std::string shown_status(const JobRow& row);

}  // namespace liqsphd
