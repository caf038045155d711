#pragma once
// Shared by the remote subcommands (remote_commands.cpp, watch_command.cpp).
#include <string>

#include "clients/cli/http_client.hpp"

namespace liqsph::cli {

struct RemoteOptions {
  std::string server, token;
  std::string id_or_case;  // the job id, or the case file for submit
  std::string out_dir = ".";
  std::string idempotency_key;
  std::string last_event_id;
  bool json = false, quiet = false;
};

// Throws std::invalid_argument for a bad server URL.
HttpClient make_client(const RemoteOptions& o);

// "/jobs/<id>" with the id percent-encoded.
std::string job_path(const std::string& id);

int watch_job(const RemoteOptions& o);

}  // namespace liqsph::cli
