// Server URLs for the remote commands, and the default the daemon's configuration implies.
#include <gtest/gtest.h>

#include <cstdlib>

#include "clients/cli/url.hpp"

namespace liqsph::cli {
namespace {

Url ok(const std::string& text) {
  std::string error;
  const auto u = parse_url(text, error);
  EXPECT_TRUE(u) << text << ": " << error;
  return u.value_or(Url{});
}

std::string refusal(const std::string& text) {
  std::string error;
  EXPECT_FALSE(parse_url(text, error)) << text;
  return error;
}

TEST(Url, HostPortAndPrefix) {
  const Url a = ok("http://127.0.0.1:8080");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, "8080");
  EXPECT_EQ(a.target("/jobs"), "/jobs");
  EXPECT_EQ(a.authority(), "127.0.0.1:8080");
  const Url b = ok("http://example.org/liqsph/");
  EXPECT_EQ(b.port, "80");
  EXPECT_EQ(b.authority(), "example.org");
  EXPECT_EQ(b.target("/jobs/x"), "/liqsph/jobs/x");
  const Url c = ok("http://[::1]:9000");
  EXPECT_EQ(c.host, "::1");
  EXPECT_EQ(c.authority(), "[::1]:9000");
  EXPECT_EQ(ok("http://localhost:00081").port, "81");
}

TEST(Url, RefusesWhatTheClientCannotUse) {
  EXPECT_NE(refusal("https://example.org").find("https is not supported"), std::string::npos);
  EXPECT_NE(refusal("ftp://x").find("must start with http://"), std::string::npos);
  EXPECT_NE(refusal("127.0.0.1:8080").find("must start with http://"), std::string::npos);
  EXPECT_NE(refusal("http://:8080").find("no host"), std::string::npos);
  EXPECT_NE(refusal("http://h:99999").find("bad port"), std::string::npos);
  EXPECT_NE(refusal("http://h:0").find("bad port"), std::string::npos);
  EXPECT_NE(refusal("http://h:80x").find("bad port"), std::string::npos);
  EXPECT_NE(refusal("http://u:p@h").find("no user name"), std::string::npos);
  EXPECT_NE(refusal("http://h/?q=1").find("no query"), std::string::npos);
  EXPECT_NE(refusal("http://[::1").find("unclosed"), std::string::npos);
}

TEST(Url, DefaultServerFlagThenEnvironmentThenTheDaemonsDefault) {
  ::unsetenv("LIQSPH_SERVER");
  EXPECT_EQ(default_server(nullptr), "http://127.0.0.1:8080");  // server/config.hpp defaults
  ::setenv("LIQSPH_SERVER", "http://10.0.0.2:9", 1);
  EXPECT_EQ(default_server(nullptr), "http://10.0.0.2:9");
  EXPECT_EQ(default_server("http://flag:1"), "http://flag:1");
  ::unsetenv("LIQSPH_SERVER");
}

TEST(Url, PathSegmentsArePercentEncoded) {
  EXPECT_EQ(encode_path_segment("80fc3cfb8a24"), "80fc3cfb8a24");
  EXPECT_EQ(encode_path_segment("../etc/passwd"), "..%2Fetc%2Fpasswd");
  EXPECT_EQ(encode_path_segment("a b?c#"), "a%20b%3Fc%23");
}

}  // namespace
}  // namespace liqsph::cli
