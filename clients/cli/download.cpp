#include "clients/cli/download.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <system_error>

namespace liqsph::cli {

namespace fs = std::filesystem;

namespace {

bool to_u64(std::string_view s, std::uint64_t& out) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size() && !s.empty();
}

fs::path with_suffix(const fs::path& p, const char* suffix) {
  fs::path q = p;
  q += suffix;
  return q;
}

// Only strong validators make a resume safe (RFC 9110 section 13.1.5: If-Range needs one).
bool strong(const std::string& etag) { return !etag.empty() && etag.rfind("W/", 0) != 0; }

}  // namespace

std::optional<ContentRange> parse_content_range(std::string_view v) {
  if (v.rfind("bytes ", 0) != 0) return std::nullopt;
  v.remove_prefix(6);
  const auto slash = v.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  ContentRange r;
  const std::string_view range = v.substr(0, slash), total = v.substr(slash + 1);
  if (total != "*") {
    std::uint64_t t = 0;
    if (!to_u64(total, t)) return std::nullopt;
    r.total = t;
  }
  if (range == "*") {
    if (!r.total) return std::nullopt;
    r.unsatisfied = true;
    return r;
  }
  const auto dash = range.find('-');
  if (dash == std::string_view::npos || !to_u64(range.substr(0, dash), r.first) ||
      !to_u64(range.substr(dash + 1), r.last) || r.last < r.first || (r.total && r.last >= *r.total))
    return std::nullopt;
  return r;
}

Headers resume_headers(const PartialDownload& partial) {
  if (partial.have == 0 || !strong(partial.etag)) return {};
  return {{"Range", "bytes=" + std::to_string(partial.have) + "-"}, {"If-Range", partial.etag}};
}

ResumeDecision decide_resume(int status, std::string_view content_range, std::string_view content_length,
                             const PartialDownload& partial) {
  ResumeDecision d;
  std::uint64_t length = 0;
  const bool has_length = to_u64(content_length, length);
  const bool asked = !resume_headers(partial).empty();
  if (status == 200) {
    d.action = ResumeAction::Restart;
    if (has_length) d.total = length;
    return d;
  }
  if (status == 206) {
    const auto r = parse_content_range(content_range);
    if (!asked || !r || r->unsatisfied) {
      d.error = "the server sent 206 with Content-Range '" + std::string(content_range) + "'";
      return d;
    }
    if (r->first != partial.have) {
      // Not where we stopped: fetch the whole file again rather than splice.
      d.action = ResumeAction::Restart;
      d.error = "range started at " + std::to_string(r->first) + ", not " + std::to_string(partial.have);
      return d;
    }
    d.action = ResumeAction::Append;
    d.total = r->total;
    return d;
  }
  if (status == 416) {
    const auto r = parse_content_range(content_range);
    if (asked && r && r->unsatisfied && r->total && *r->total == partial.have) {
      d.action = ResumeAction::Complete;
      d.total = r->total;
    } else {
      d.action = ResumeAction::Restart;  // our part is longer than the file: start over
    }
    return d;
  }
  d.error = "HTTP " + std::to_string(status);
  return d;
}

DownloadResult download_file(const HttpClient& client, const std::string& path, const fs::path& dest, int retries,
                             const std::function<void(const HttpResponse&, const std::string&)>& on_error) {
  const fs::path part = with_suffix(dest, ".part"), tag = with_suffix(dest, ".part.etag");
  DownloadResult result;
  bool use_range = true;  // false after the server turned a resumed request down
  for (int attempt = 0;; ++attempt) {
    if (attempt > retries) throw HttpError("download of " + path + " failed after " + std::to_string(attempt) + " attempts");
    PartialDownload partial;
    std::error_code ec;
    if (use_range && fs::exists(part, ec)) {
      partial.have = fs::file_size(part, ec);
      std::ifstream(tag) >> partial.etag;
    }
    const Headers range = use_range ? resume_headers(partial) : Headers{};
    if (attempt == 0 && !range.empty()) result.resumed = partial.have;
    result.attempts = attempt + 1;

    std::FILE* out = nullptr;
    ResumeDecision decision;
    std::uint64_t written = 0;
    HttpResponse failed;  // an error answer, with its (problem+json) body
    bool retry_whole = false;
    try {
      client.stream(
          path, range,
          [&](const HttpResponse& head) {
            if (head.status != 200 && head.status != 206 && head.status != 416) {
              failed = head;
              return true;  // read the problem document
            }
            decision = decide_resume(head.status, head.header("content-range"), head.header("content-length"), partial);
            if (decision.action == ResumeAction::Fail) throw HttpError("download of " + path + ": " + decision.error);
            if (decision.action == ResumeAction::Complete) return false;
            if (decision.action == ResumeAction::Restart && head.status != 200) {
              retry_whole = true;  // ask again, without a Range
              return false;
            }
            const bool append = decision.action == ResumeAction::Append;
            out = std::fopen(part.c_str(), append ? "ab" : "wb");
            if (!out) throw HttpError("cannot write " + part.string());
            written = append ? partial.have : 0;
            use_range = true;  // bytes from here on belong to this ETag
            std::ofstream(tag, std::ios::trunc) << head.header("etag");
            return true;
          },
          [&](std::string_view data) {
            if (failed.status != 0) {
              if (failed.body.size() < (64u << 10)) failed.body.append(data);
              return true;
            }
            if (std::fwrite(data.data(), 1, data.size(), out) != data.size()) throw HttpError("cannot write " + part.string());
            written += data.size();
            return true;
          },
          std::chrono::seconds(60));
    } catch (const HttpError&) {
      if (out) std::fclose(out);
      if (failed.status != 0 || attempt >= retries) throw;
      continue;  // a broken transfer: what arrived stays in .part, the next attempt asks for the rest
    }
    if (failed.status != 0) {
      on_error(failed, path);  // throws
      throw HttpError("download of " + path + ": HTTP " + std::to_string(failed.status));
    }
    if (out && std::fclose(out) != 0) throw HttpError("cannot write " + part.string());
    if (retry_whole) {
      use_range = false;
      continue;
    }
    if (decision.action == ResumeAction::Complete) written = partial.have;
    if (decision.total && written != *decision.total) continue;  // cut short without an error: resume
    fs::rename(part, dest, ec);
    if (ec) throw HttpError("cannot rename " + part.string() + " to " + dest.string() + ": " + ec.message());
    fs::remove(tag, ec);
    result.bytes = written;
    return result;
  }
}

}  // namespace liqsph::cli
