#pragma once
// Downloads that resume (curl -C - style, RFC 9110 sections 14.2-14.4): the bytes go to
// `<dest>.part`, and the ETag they came with to `<dest>.part.etag`. A later attempt asks for
// the rest with `Range: bytes=<have>-` and `If-Range: <etag>`, so a file that changed on the
// server is fetched whole again instead of being spliced. `<dest>` appears, by rename, only
// once it is complete.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "clients/cli/http_client.hpp"

namespace liqsph::cli {

// "bytes first-last/total" or "bytes */total" (unsatisfied: first = last = 0).
struct ContentRange {
  std::uint64_t first = 0, last = 0;
  std::optional<std::uint64_t> total;  // absent for "/*"
  bool unsatisfied = false;
};
std::optional<ContentRange> parse_content_range(std::string_view value);

// What is already on disk from an earlier attempt.
struct PartialDownload {
  std::uint64_t have = 0;
  std::string etag;  // the validator the bytes came with ("" = unknown: no resume)
};

// The Range and If-Range headers for the next request (none when there is nothing to resume).
Headers resume_headers(const PartialDownload& partial);

enum class ResumeAction {
  Append,    // 206 at our offset: append the body
  Restart,   // 200 (range ignored, or the file changed): truncate, write the body
  Complete,  // 416 and we already hold every byte
  Fail,
};
struct ResumeDecision {
  ResumeAction action = ResumeAction::Fail;
  std::optional<std::uint64_t> total;  // the whole file's size, when the answer says it
  std::string error;
};
// What to do with the answer (status, Content-Range, Content-Length) to a request made with
// resume_headers(partial).
ResumeDecision decide_resume(int status, std::string_view content_range, std::string_view content_length,
                             const PartialDownload& partial);

struct DownloadResult {
  std::uint64_t bytes = 0;    // size of the complete file
  std::uint64_t resumed = 0;  // bytes that were already there from an earlier attempt
  int attempts = 0;
};

// Downloads `path` to `dest`, resuming whatever an earlier attempt left behind and retrying a
// broken transfer up to `retries` times. The answer to a request that fails (for example
// a 404 result-not-ready) is passed to `on_error`, which throws; it is thrown from here.
DownloadResult download_file(const HttpClient& client, const std::string& path, const std::filesystem::path& dest,
                             int retries, const std::function<void(const HttpResponse&, const std::string&)>& on_error);

}  // namespace liqsph::cli
