// libFuzzer target: bytes -> the HTTP request parser, set up as the daemon's connection
// sets it up (Session::read in server/http_server.cpp: header and body limits) -> every
// request that parses -> liqsphd::route() on a real Service: a real SQLite store in a
// temporary data folder, the shipped cases, two tokens, and two jobs made once at start-up
// (one run to completion, so that the result routes read a real HDF5 file; one queued).
//
// The bytes are one connection's worth: requests are parsed one after the other from the
// same buffer, as a kept-alive connection pipelining them would be. In a request target,
// "@JOB@" stands for the finished job's id (for DELETE: the queued job's, so that a dismissal
// cannot take the results away from the rest of the run).
//
// The contract checked, beyond "no crash, no sanitizer report":
//  - no request makes route() answer 500 (it catches every exception as 500: an input
//    reaching one is a bug, in a route or below it);
//  - every refusal (status >= 400) is application/problem+json whose body is an object
//    with the same status and a type;
//  - a file reply names a file inside the data folder's jobs/ or the cases folder, and a
//    stream reply a job that exists.
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "server/router.hpp"
#include "server/service.hpp"

namespace {

namespace fs = std::filesystem;
namespace http = boost::beast::http;
using liqsphd::Reply;
using liqsphd::Request;

constexpr const char* kAdminSecret = "fuzz-admin-secret";
constexpr int kMaxRequestsPerInput = 8;

struct World {
  fs::path root;
  std::unique_ptr<liqsphd::Service> svc;
  std::string done_id, queued_id;
};
World* world = nullptr;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_http_request: %s\n", what.c_str());
  std::abort();
}

std::string read_source(const std::string& rel) {
  std::FILE* f = std::fopen((std::string(LIQSPH_SOURCE_DIR) + "/" + rel).c_str(), "rb");
  if (!f) fail("cannot read " + rel);
  std::string s;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
  std::fclose(f);
  return s;
}

Reply submit(const std::string& body) {
  Request req{http::verb::post, "/jobs", 11};
  req.set(http::field::host, "localhost");
  req.set(http::field::content_type, "application/json");
  req.set(http::field::authorization, std::string("Bearer ") + kAdminSecret);
  req.body() = body;
  req.prepare_payload();
  return liqsphd::route(*world->svc, req);
}

std::string submitted_id(const Reply& r) {
  if (r.status != http::status::created) fail("start-up submission refused: " + r.body);
  return nlohmann::json::parse(r.body).at("jobID").get<std::string>();
}

void remove_world() {
  if (!world) return;
  world->svc.reset();
  std::error_code ec;
  fs::remove_all(world->root, ec);
}

bool inside(const fs::path& p, const fs::path& dir) {
  const auto rel = fs::weakly_canonical(p).lexically_relative(fs::weakly_canonical(dir));
  return !rel.empty() && *rel.begin() != "..";
}

void check_reply(const Request& req, const Reply& r) {
  const auto status = static_cast<int>(r.status);
  const std::string what = std::string(req.method_string()) + " " + std::string(req.target()) + " -> " +
                           std::to_string(status) + " ";
  if (r.stream) {
    if (!world->svc->store.get(r.stream->job_id)) fail(what + "streams a job that does not exist");
    return;
  }
  if (status == 500) fail(what + "internal error: " + r.body);
  if (r.file) {
    const auto& w = *world;
    if (!inside(r.file->path, w.svc->config.data_dir / "jobs") && !inside(r.file->path, w.svc->config.cases_dir))
      fail(what + "serves a file outside the job and case folders: " + r.file->path.string());
  }
  if (status >= 400) {
    if (r.content_type != "application/problem+json") fail(what + "refusal is " + r.content_type);
    const auto p = nlohmann::json::parse(r.body, nullptr, false);
    if (!p.is_object() || !p.contains("type") || p.value("status", 0) != status)
      fail(what + "refusal without a problem document of that status: " + r.body);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  world = new World;
  world->root = fs::temp_directory_path() / ("liqsph-fuzz-http-" + std::to_string(::getpid()));
  fs::remove_all(world->root);
  fs::create_directories(world->root / "data");
  liqsphd::Config c;
  c.data_dir = world->root / "data";
  c.cases_dir = fs::path(LIQSPH_SOURCE_DIR) / "cases";
  c.cores = c.workers = c.threads_per_worker = 1;
  c.progress_period_s = 0.05;
  c.tokens = {{"admin", kAdminSecret, true}, {"alice", "fuzz-alice-secret", false}};
  // A few accepted jobs at most: then every valid submission is "queue full", and the
  // SQLite file stays small however long the run.
  c.limits.max_queued = 4;
  world->svc = std::make_unique<liqsphd::Service>(c);
  std::atexit(remove_world);

  // The tiny case, cut to two snapshots, run to the end by one worker.
  auto tiny = nlohmann::json::parse(read_source("tests/server/data/tiny.json"));
  tiny["numerics"]["end_time"] = 0.01;
  tiny["output"]["snapshot_times"] = {0.0, 0.01};
  world->done_id = submitted_id(submit(tiny.dump()));
  world->svc->executor->start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  for (;;) {
    const auto row = world->svc->store.get(world->done_id);
    if (row && row->status == "successful") break;
    if (!row || row->status == "failed" || std::chrono::steady_clock::now() > deadline)
      fail("the start-up job did not succeed: " + (row ? row->status + " " + row->message : "gone"));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  world->svc->executor->drain();  // no worker from here on: the fuzzed submissions stay queued
  world->queued_id = submitted_id(submit(tiny.dump()));
  std::fprintf(stderr, "fuzz_http_request: data folder %s, jobs %s (successful) and %s (queued)\n",
               world->root.c_str(), world->done_id.c_str(), world->queued_id.c_str());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto& svc = *world->svc;
  boost::beast::flat_buffer buffer;
  if (size > 0) {
    auto in = buffer.prepare(size);
    std::memcpy(in.data(), data, size);
    buffer.commit(size);
  }
  for (int n = 0; n < kMaxRequestsPerInput && buffer.size() > 0; ++n) {
    http::request_parser<http::string_body> parser;
    parser.header_limit(static_cast<std::uint32_t>(svc.config.limits.max_header_bytes));
    parser.body_limit(svc.config.limits.max_body_bytes);
    boost::beast::error_code ec;
    while (!ec && !parser.is_done() && buffer.size() > 0) buffer.consume(parser.put(buffer.data(), ec));
    if (ec == http::error::need_more) ec = {};
    // The bytes end here: what http::async_read does when the client closes.
    if (!ec && !parser.is_done()) {
      if (!parser.got_some()) return 0;
      parser.put_eof(ec);
    }
    if (ec || !parser.is_done()) return 0;  // the daemon answers 400/413/431 and closes
    Request req = parser.release();
    std::string target(req.target());
    if (const auto at = target.find("@JOB@"); at != std::string::npos) {
      target.replace(at, 5, req.method() == http::verb::delete_ ? world->queued_id : world->done_id);
      req.target(target);
    }
    const Reply r = liqsphd::route(svc, req);
    check_reply(req, r);
    if (r.stream || !req.keep_alive()) return 0;  // the connection is handed over, or closed
  }
  return 0;
}
