// Resumable downloads: the Range / If-Range decision table, then download_file against a
// scripted server that cuts the body short, changes the file under a resume, or answers 416.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "clients/cli/download.hpp"
#include "tests/clients/stub_server.hpp"

namespace liqsph::cli {
namespace {

namespace fs = std::filesystem;
using testing::StubServer;

TEST(ContentRange, ParsesAndRefuses) {
  auto r = parse_content_range("bytes 100-199/1000");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->first, 100u);
  EXPECT_EQ(r->last, 199u);
  EXPECT_EQ(*r->total, 1000u);
  r = parse_content_range("bytes */1000");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->unsatisfied);
  EXPECT_FALSE(parse_content_range("bytes 5-4/10"));
  EXPECT_FALSE(parse_content_range("bytes 0-10/10"));  // last beyond the end
  EXPECT_FALSE(parse_content_range("items 0-1/2"));
  EXPECT_FALSE(parse_content_range("bytes */*"));
  EXPECT_FALSE(parse_content_range(""));
  EXPECT_FALSE(parse_content_range("bytes 0-1/2x"));
}

TEST(ResumeHeaders, OnlyWithBytesAndAStrongValidator) {
  EXPECT_TRUE(resume_headers({0, "\"a\""}).empty());
  EXPECT_TRUE(resume_headers({10, ""}).empty());
  EXPECT_TRUE(resume_headers({10, "W/\"a\""}).empty());  // weak: If-Range needs a strong one
  const Headers h = resume_headers({300000, "\"a74794-b029c\""});
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0], (std::pair<std::string, std::string>{"Range", "bytes=300000-"}));
  EXPECT_EQ(h[1], (std::pair<std::string, std::string>{"If-Range", "\"a74794-b029c\""}));
}

TEST(DecideResume, EveryAnswer) {
  const PartialDownload p{400, "\"e\""};
  auto d = decide_resume(206, "bytes 400-999/1000", "600", p);
  EXPECT_EQ(d.action, ResumeAction::Append);
  EXPECT_EQ(*d.total, 1000u);
  d = decide_resume(200, "", "1000", p);  // If-Range did not match: the whole (new) file
  EXPECT_EQ(d.action, ResumeAction::Restart);
  EXPECT_EQ(*d.total, 1000u);
  EXPECT_EQ(decide_resume(206, "bytes 0-999/1000", "1000", p).action, ResumeAction::Restart);
  EXPECT_EQ(decide_resume(416, "bytes */400", "", p).action, ResumeAction::Complete);
  EXPECT_EQ(decide_resume(416, "bytes */300", "", p).action, ResumeAction::Restart);  // ours is longer
  EXPECT_EQ(decide_resume(206, "garbage", "", p).action, ResumeAction::Fail);
  EXPECT_EQ(decide_resume(206, "bytes 0-9/10", "", PartialDownload{}).action, ResumeAction::Fail);  // not asked
  EXPECT_EQ(decide_resume(500, "", "", p).action, ResumeAction::Fail);
}

std::string payload(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += static_cast<char>('a' + (i * 7) % 26);
  return s;
}

std::string head(int status, const std::string& extra) {
  const char* reason = status == 200 ? "OK" : status == 206 ? "Partial Content" : status == 416 ? "Range Not Satisfiable" : "Not Found";
  return "HTTP/1.1 " + std::to_string(status) + " " + reason + "\r\nConnection: close\r\n" + extra + "\r\n";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const char* name) {
  const fs::path d = fs::path(::testing::TempDir()) / (std::string("liqsph_dl_") + name + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

HttpClient client_for(const StubServer& s) {
  std::string error;
  return HttpClient(*parse_url(s.url(), error), "tok");
}

auto never = [](const HttpResponse& r, const std::string&) { FAIL() << "unexpected HTTP " << r.status; };

TEST(DownloadFile, ACutTransferResumesWithRangeAndIfRange) {
  const std::string body = payload(200000);
  StubServer server({
      [&](const std::string&, StubServer::tcp::socket& s) {  // 200, but only 70000 bytes arrive
        StubServer::write(s, head(200, "ETag: \"v1\"\r\nContent-Length: 200000\r\n") + body.substr(0, 70000));
      },
      [&](const std::string& req, StubServer::tcp::socket& s) {
        if (req.find("Range: bytes=70000-\r\n") == std::string::npos || req.find("If-Range: \"v1\"\r\n") == std::string::npos)
          return StubServer::write(s, head(400, "Content-Length: 0\r\n"));
        StubServer::write(s, head(206, "ETag: \"v1\"\r\nContent-Range: bytes 70000-199999/200000\r\nContent-Length: 130000\r\n") +
                                 body.substr(70000));
      },
  });
  const fs::path dir = scratch("cut");
  const auto r = download_file(client_for(server), "/jobs/j/results/results.h5", dir / "results.h5", 3, never);
  EXPECT_EQ(r.bytes, 200000u);
  EXPECT_EQ(r.attempts, 2);
  EXPECT_EQ(slurp(dir / "results.h5"), body);
  EXPECT_FALSE(fs::exists(dir / "results.h5.part"));
  EXPECT_FALSE(fs::exists(dir / "results.h5.part.etag"));
  const auto reqs = server.requests();
  ASSERT_EQ(reqs.size(), 2u);
  EXPECT_EQ(reqs[0].rfind("GET /jobs/j/results/results.h5 HTTP/1.1\r\n", 0), 0u);
  EXPECT_NE(reqs[0].find("Authorization: Bearer tok\r\n"), std::string::npos);
  EXPECT_EQ(reqs[0].find("Range:"), std::string::npos);
  fs::remove_all(dir);
}

TEST(DownloadFile, AFileChangedOnTheServerIsFetchedWholeAgain) {
  const std::string v2 = payload(5000).substr(1) + "!";
  StubServer server({[&](const std::string& req, StubServer::tcp::socket& s) {
    // If-Range "v1" no longer matches: RFC 9110 says send the whole representation, 200
    EXPECT_NE(req.find("If-Range: \"v1\""), std::string::npos);
    StubServer::write(s, head(200, "ETag: \"v2\"\r\nContent-Length: 5000\r\n") + v2);
  }});
  const fs::path dir = scratch("changed");
  std::ofstream(dir / "r.h5.part", std::ios::binary) << "stale bytes of version one";
  std::ofstream(dir / "r.h5.part.etag") << "\"v1\"";
  const auto r = download_file(client_for(server), "/f", dir / "r.h5", 3, never);
  EXPECT_EQ(r.resumed, 26u);
  EXPECT_EQ(slurp(dir / "r.h5"), v2);
  fs::remove_all(dir);
}

TEST(DownloadFile, AlreadyCompletePartAndErrorsWithProblemBodies) {
  StubServer server({
      [&](const std::string&, StubServer::tcp::socket& s) {
        StubServer::write(s, head(416, "Content-Range: bytes */3\r\nContent-Length: 0\r\n"));
      },
      [&](const std::string&, StubServer::tcp::socket& s) {
        const std::string problem = R"({"type":"result-not-ready","title":"Result not ready","status":404})";
        StubServer::write(s, head(404, "Content-Type: application/problem+json\r\nContent-Length: " +
                                           std::to_string(problem.size()) + "\r\n") + problem);
      },
  });
  const fs::path dir = scratch("done");
  std::ofstream(dir / "x.part", std::ios::binary) << "abc";
  std::ofstream(dir / "x.part.etag") << "\"e\"";
  EXPECT_EQ(download_file(client_for(server), "/x", dir / "x", 1, never).bytes, 3u);
  EXPECT_EQ(slurp(dir / "x"), "abc");
  int status = 0;
  std::string body;
  EXPECT_THROW(download_file(client_for(server), "/y", dir / "y", 1,
                             [&](const HttpResponse& r, const std::string&) {
                               status = r.status;
                               body = r.body;
                               throw std::runtime_error("not ready");
                             }),
               std::runtime_error);
  EXPECT_EQ(status, 404);
  EXPECT_NE(body.find("Result not ready"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "y"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace liqsph::cli
