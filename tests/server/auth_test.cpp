// Bearer tokens: required when configured (and always off loopback); a token sees only its
// own jobs unless it is an admin token.
#include <gtest/gtest.h>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

const Headers kAlice{{"Authorization", "Bearer alice-secret"}};
const Headers kBob{{"Authorization", "Bearer bob-secret-1"}};
const Headers kRoot{{"Authorization", "Bearer root-secret"}};

TEST(Auth, TokensSeparateOwnersAndAdminSeesAll) {
  auto root = make_temp_dir("auth");
  Daemon d(root, {"--token", "alice:alice-secret", "--token", "bob:bob-secret-1", "--token", "root:root-secret:admin"});
  auto anon = d.get("/jobs");
  EXPECT_EQ(anon.status, 401);
  EXPECT_EQ(anon.json()["type"], "/problems/unauthorized");
  EXPECT_NE(anon.header("www-authenticate").find("Bearer"), std::string::npos);
  EXPECT_EQ(d.get("/jobs", {{"Authorization", "Bearer alice-secreT"}}).status, 401);
  EXPECT_EQ(d.get("/jobs", {{"Authorization", "Basic YWxpY2U6eA=="}}).status, 401);
  EXPECT_EQ(d.get("/health").status, 200);  // for load balancers

  auto doc = tiny_case(0.002);
  EXPECT_EQ(d.post("/jobs", doc.dump()).status, 401);
  auto sub = d.post("/jobs", doc.dump(), kAlice);
  ASSERT_EQ(sub.status, 201);
  const std::string id = sub.json()["jobID"];
  EXPECT_EQ(d.wait_done(id, 60, kAlice)["status"], "successful");

  EXPECT_EQ(d.get("/jobs/" + id, kBob).status, 404);
  EXPECT_EQ(d.get("/jobs/" + id + "/results/results.h5", kBob).status, 404);
  EXPECT_EQ(d.get("/jobs/" + id + "/events", kBob).status, 404);
  EXPECT_EQ(d.del("/jobs/" + id, kBob).status, 404);
  EXPECT_EQ(d.get("/jobs", kBob).json()["jobs"].size(), 0u);
  EXPECT_EQ(d.get("/jobs", kAlice).json()["jobs"].size(), 1u);
  EXPECT_EQ(d.get("/jobs", kRoot).json()["jobs"].size(), 1u);
  EXPECT_EQ(d.get("/jobs/" + id + "/results/results.h5", kRoot).status, 200);
  // The same idempotency key from another owner is another job.
  auto a1 = d.post("/jobs", doc.dump(), {kAlice[0], {"Idempotency-Key", "same"}});
  auto b1 = d.post("/jobs", doc.dump(), {kBob[0], {"Idempotency-Key", "same"}});
  EXPECT_NE(a1.json()["jobID"], b1.json()["jobID"]);
  EXPECT_EQ(d.del("/jobs/" + id, kAlice).status, 200);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

TEST(Auth, RefusesToListenOffLoopbackWithoutTokens) {
  auto root = make_temp_dir("noauth");
  const std::string cmd = std::string("'") + LIQSPHD_BIN + "' --address 0.0.0.0 --port 0 --data-dir '" +
                          (root / "var").string() + "' 2> '" + (root / "log").string() + "'";
  const int rc = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  EXPECT_NE(read_text(root / "log").find("requires at least one token"), std::string::npos);
  fs::remove_all(root);
}

}  // namespace
