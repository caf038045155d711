// The dashboard's routes against a real daemon (issue 11 §2): GET /ui/ serves the files
// compiled in from server/ui/ byte for byte, with a Content-Security-Policy; a browser's
// GET / is sent there while an API client's still gets the JSON landing page; the files
// need no token where the API does; and GET /studies lists the studies the page shows.
// The page itself is driven in Chromium by tests/ui/new_user_test.sh.
#include <gtest/gtest.h>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

const Headers kBrowser{{"Accept", "text/html,application/xhtml+xml,application/xml;q=0.9,*/*;q=0.8"}};

TEST(Dashboard, ServesItsFilesAsWrittenWithAPolicy) {
  auto root = make_temp_dir("ui");
  Daemon d(root);
  for (const char* file : {"index.html", "canvas.js", "dashboard.js", "dashboard.css", "favicon.svg"}) {
    const auto r = d.get(std::string("/ui/") + file);
    ASSERT_EQ(r.status, 200) << file;
    EXPECT_EQ(r.body, source_file(std::string("server/ui/") + file)) << file;
    EXPECT_NE(r.header("content-security-policy").find("default-src 'self'"), std::string::npos);
    EXPECT_EQ(r.header("x-content-type-options"), "nosniff");
  }
  EXPECT_EQ(d.get("/ui/index.html").header("content-type"), "text/html; charset=utf-8");
  EXPECT_EQ(d.get("/ui/dashboard.js").header("content-type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(d.get("/ui/").body, source_file("server/ui/index.html"));

  const auto missing = d.get("/ui/secret.txt");
  EXPECT_EQ(missing.status, 404);
  EXPECT_NE(missing.body.find("dashboard.js"), std::string::npos) << missing.body;  // says what there is
  EXPECT_EQ(d.get("/ui/../jobs").status, 404);
  EXPECT_EQ(d.post("/ui/", "{}", {{"Content-Type", "application/json"}}).status, 405);

  const auto bare = d.get("/ui");
  EXPECT_EQ(bare.status, 303);
  EXPECT_EQ(bare.header("location"), "/ui/");
  const auto browser = d.get("/", kBrowser);
  EXPECT_EQ(browser.status, 303);
  EXPECT_EQ(browser.header("location"), "/ui/");
  const auto client = d.get("/");
  ASSERT_EQ(client.status, 200);
  EXPECT_EQ(client.json()["title"], "liqsphd");
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Dashboard, TheFilesNeedNoTokenWhereTheApiDoes) {
  auto root = make_temp_dir("ui-token");
  Daemon d(root, {"--token", "alice:alice-secret-1"});
  EXPECT_EQ(d.get("/ui/").status, 200);
  EXPECT_EQ(d.get("/ui/dashboard.js").status, 200);
  EXPECT_EQ(d.get("/", kBrowser).status, 303);
  EXPECT_EQ(d.get("/").status, 401);
  EXPECT_EQ(d.get("/jobs").status, 401);
  EXPECT_EQ(d.get("/studies").status, 401);
  EXPECT_EQ(d.get("/studies", {{"Authorization", "Bearer alice-secret-1"}}).status, 200);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Dashboard, StudiesAreListedNewestFirstWithTheirProgress) {
  auto root = make_temp_dir("ui-studies");
  Daemon d(root);
  EXPECT_EQ(d.get("/studies").json()["studies"], json::array());
  const auto study = json::parse(source_file("studies/couette-refine.json")).dump();
  const auto a = d.post("/studies", study);
  ASSERT_EQ(a.status, 201) << a.body;
  const auto b = d.post("/studies", study);
  ASSERT_EQ(b.status, 201) << b.body;
  const std::string first = a.json()["studyID"], second = b.json()["studyID"];
  (void)d.get("/studies/" + first + "/events");  // ends once every member of the first finished

  const json list = d.get("/studies").json()["studies"];
  ASSERT_EQ(list.size(), 2u) << list.dump();
  EXPECT_EQ(list[0]["studyID"], second);
  EXPECT_EQ(list[1]["studyID"], first);
  EXPECT_EQ(list[1]["status"], "successful");
  EXPECT_EQ(list[1]["progress"], 100);
  EXPECT_EQ(list[1]["message"], "3 of 3 members finished");
  EXPECT_FALSE(list[1].contains("members"));  // one GET away, at its href
  EXPECT_EQ(d.get(list[1]["href"].get<std::string>().substr(list[1]["href"].get<std::string>().find("/studies"))).status, 200);
  EXPECT_EQ(d.get("/studies?limit=1").json()["studies"].size(), 1u);
  EXPECT_EQ(d.get("/studies?limit=0").status, 400);
  EXPECT_EQ(d.get("/studies?limit=x").status, 400);

  ASSERT_EQ(d.del("/studies/" + second).status, 200);
  EXPECT_EQ(d.get("/studies").json()["studies"].size(), 1u);  // a dismissed study leaves the list
  EXPECT_EQ(d.get("/studies?dismissed=true").json()["studies"].size(), 2u);
  EXPECT_EQ(d.get("/studies?dismissed=false").json()["studies"].size(), 1u);
  const auto yes = d.get("/studies?dismissed=yes");  // was taken as false
  EXPECT_EQ(yes.status, 400);
  EXPECT_NE(yes.body.find("dismissed must be true or false"), std::string::npos) << yes.body;
  // a parameter given twice is refused, not settled by the last (it was taken as false)
  const auto twice = d.get("/studies?dismissed=true&dismissed=false");
  EXPECT_EQ(twice.status, 400);
  EXPECT_NE(twice.body.find("'dismissed' is given more than once"), std::string::npos) << twice.body;
  EXPECT_EQ(d.get("/studies?limit=1&limit=1").status, 400);
  EXPECT_EQ(d.get("/studies?=x&=y").status, 200);  // an empty name names no parameter
  // the self link keeps the query that chose the list
  const std::string self = d.get("/studies?dismissed=true&limit=5").json()["links"][0]["href"];
  EXPECT_TRUE(self.ends_with("/studies?dismissed=true&limit=5")) << self;
  const std::string plain = d.get("/studies").json()["links"][0]["href"];
  EXPECT_TRUE(plain.ends_with("/studies")) << plain;
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

}  // namespace
