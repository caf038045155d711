// Studies through the daemon (issue 10 §1, §6): the shipped Poiseuille study submitted with
// POST /studies runs as four ordinary jobs, survives a kill -9 with every member run to
// completion once, and GET /studies/{id} gives the table with the observed order; bad
// studies are refused with the pointer of each violation and store nothing.
#include <gtest/gtest.h>

#include <algorithm>

#include "daemon.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

json poiseuille_study() { return json::parse(source_file("studies/poiseuille-refine.json")); }

TEST(Studies, APoiseuilleStudySurvivesKillDashNineAndObservesSecondOrder) {
  auto root = make_temp_dir("studies");
  auto d = std::make_unique<Daemon>(root);
  auto r = d->post("/studies", poiseuille_study().dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const json created = r.json();
  const std::string id = created["studyID"];
  ASSERT_EQ(created["members"].size(), 4u);
  // cheapest first: the coarsest member (20 across) is queued first
  std::vector<std::string> jobs;
  for (const auto& m : created["members"]) jobs.push_back(m["jobID"]);
  const auto listed = d->get("/jobs?limit=10").json()["jobs"];  // newest first
  ASSERT_EQ(listed.size(), 4u);
  EXPECT_EQ(listed.back()["jobID"], created["members"][0]["jobID"]);

  // kill -9 once the second member runs
  for (int i = 0; i < 4000; ++i) {
    if (d->get("/jobs/" + jobs[1]).json()["status"] == "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  d->kill9();
  d->start();
  for (const auto& j : jobs) EXPECT_EQ(d->wait_done(j, 300)["status"], "successful") << j;
  for (const auto& j : jobs) EXPECT_LE(d->get("/jobs/" + j).json()["attempts"].get<int>(), 2);
  EXPECT_EQ(d->get("/jobs?limit=10").json()["jobs"].size(), 4u);  // nothing run twice as a new job

  const json s = d->get("/studies/" + id).json();
  EXPECT_EQ(s["status"], "successful");
  const json& t = s["table"];
  ASSERT_EQ(t["members"].size(), 4u);
  for (const json& m : t["members"]) {  // the run's own CPU time and particle state, also through the daemon
    EXPECT_GT(m["cpu_seconds"].is_number() ? m["cpu_seconds"].get<double>() : -1.0, 0.0) << m.dump();
    EXPECT_GT(m["state_memory_mb"].is_number() ? m["state_memory_mb"].get<double>() : -1.0, 0.0) << m.dump();
  }
  bool seen = false;
  for (const json& a : t["analysis"]) {
    if (a["quantity"] != "linf_error") continue;
    seen = true;
    EXPECT_GE(a["observed_order"].get<double>(), 1.7) << a.dump();
    EXPECT_LE(a["observed_order"].get<double>(), 2.3) << a.dump();
  }
  EXPECT_TRUE(seen) << t.dump();
  const auto csv = d->get("/studies/" + id + "/table.csv");
  EXPECT_EQ(csv.status, 200);
  EXPECT_EQ(std::count(csv.body.begin(), csv.body.end(), '\n'), 5) << csv.body;  // a header and 4 members
  EXPECT_EQ(csv.body.rfind("member,spacing,outcome", 0), 0u) << csv.body;
  // the plots, linked from the study
  const auto plot = d->get("/studies/" + id + "/plots/error-vs-wall.svg");
  EXPECT_EQ(plot.status, 200);
  EXPECT_EQ(plot.body.rfind("<svg", 0), 0u) << plot.body.substr(0, 200);
  EXPECT_EQ(d->get("/studies/" + id + "/plots/linf_error-vs-spacing.svg").status, 200);
  EXPECT_NE(s.dump().find("/plots/cost-vs-particles.svg"), std::string::npos);
  EXPECT_EQ(d->get("/studies/" + id + "/plots/nothing.svg").status, 404);

  // DELETE dismisses every member
  EXPECT_EQ(d->del("/studies/" + id).status, 200);
  for (const auto& j : jobs) EXPECT_EQ(d->get("/jobs/" + j).status, 410);
  // then the study is gone, as a dismissed job is: its status, table and plots (its stream
  // still answers, as a job's does, so that a follower gets its end)
  const auto gone = d->get("/studies/" + id);
  EXPECT_EQ(gone.status, 410);
  EXPECT_EQ(gone.json()["type"].get<std::string>().find("study-dismissed") != std::string::npos, true) << gone.body;
  EXPECT_EQ(d->get("/studies/" + id + "/table.csv").status, 410);
  EXPECT_EQ(d->get("/studies/" + id + "/plots/error-vs-wall.svg").status, 410);
  EXPECT_EQ(d->del("/studies/" + id).status, 410);
  // the list still names it where asked to, as dismissed
  const auto with_dismissed = d->get("/studies?dismissed=true").json()["studies"];
  const auto it =
      std::find_if(with_dismissed.begin(), with_dismissed.end(), [&](const auto& s) { return s["studyID"] == id; });
  ASSERT_NE(it, with_dismissed.end()) << with_dismissed.dump();
  EXPECT_EQ((*it)["status"], "dismissed");
  EXPECT_EQ(d->terminate(), 0);
  fs::remove_all(root);
}

TEST(Studies, BadStudiesAreRefusedWithTheirPointersAndStoreNothing) {
  auto root = make_temp_dir("studies-bad");
  Daemon d(root, {"--max-particles", "500", "--max-study-members", "16"});
  auto refuse = [&](const json& study, int status, const std::string& pointer, const std::string& says) {
    auto r = d.post("/studies", study.dump());
    EXPECT_EQ(r.status, status) << r.body;
    const json p = r.json();
    bool found = false;
    for (const auto& v : p["violations"])
      found |= v["pointer"] == pointer && v["message"].get<std::string>().find(says) != std::string::npos;
    EXPECT_TRUE(found) << "no violation at " << pointer << " saying '" << says << "': " << r.body;
  };
  json s = poiseuille_study();
  s["axes"] = json::array({json{{"pointer", "numerics/end_time"}, {"values", {0.1}}}});
  refuse(s, 422, "/axes/0/pointer", "");
  s["axes"] = json::array({json{{"name", "dt"}, {"pointer", "/numerics/time_step/dt"}, {"values", {1e-4, -1}}}});
  refuse(s, 422, "/base/numerics/time_step/dt", "member 1 (dt = -1)");
  json axis{{"pointer", "/numerics/end_time"}, {"values", json::array()}};
  for (int i = 1; i <= 10; ++i) axis["values"].push_back(0.1 * i);
  s["axes"] = json::array({axis, axis, axis, axis, axis, axis});  // a million members
  refuse(s, 422, "/axes", "more than 16 members");
  s = poiseuille_study();  // 40 x 20 at the finest level: over this server's 500 particles
  refuse(s, 422, "/base/bodies", "member 3");
  s["base"] = "no-such-case";
  refuse(s, 422, "/base", "no-such-case");
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 0u);
  EXPECT_EQ(d.get("/studies/0123").status, 404);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

// The OGC face of the same: the process sph-study, executed with the study as its inputs.
TEST(Studies, TheSphStudyProcessRunsAStudyOfInlineCases) {
  auto root = make_temp_dir("studies-ogc");
  Daemon d(root);
  const auto procs = d.get("/processes").json()["processes"];
  ASSERT_EQ(procs.size(), 2u);
  EXPECT_EQ(procs[1]["id"], "sph-study");
  EXPECT_EQ(d.get("/processes/sph-study").json()["inputs"]["axes"]["minOccurs"], 1);
  EXPECT_EQ(d.get("/schemas/study").status, 200);
  json study{{"base", tiny_case(0.02)},
             {"axes", json::array({json{{"name", "c0"}, {"pointer", "/materials/water/sound_speed"}, {"values", {15, 20}}}})}};
  auto r = d.post("/processes/sph-study/execution", json{{"inputs", {{"study", study}}}}.dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const json created = r.json();
  const std::string id = created["studyID"];
  for (const auto& m : created["members"]) EXPECT_EQ(d.wait_done(m["jobID"])["status"], "successful");
  const json whole = d.get("/studies/" + id).json();
  const json t = whole["table"];
  ASSERT_EQ(whole["status"], "successful") << whole.dump();
  // an OGC statusInfo too: jobID, processID, progress; and /jobs/{jobID} sends the client to it
  EXPECT_EQ(created["jobID"], id);
  EXPECT_EQ(whole["processID"], "sph-study");
  EXPECT_EQ(whole["progress"], 100);
  const auto redirect = d.get("/jobs/" + id);
  EXPECT_EQ(redirect.status, 303);
  EXPECT_EQ(redirect.header("location"), "/studies/" + id);
  ASSERT_EQ(t["members"].size(), 2u);
  for (const auto& m : t["members"]) {
    EXPECT_EQ(m["outcome"], "completed");
    EXPECT_GT(m["steps"].get<long>(), 0);
  }
  // the CLI submits the same study, waits and writes the daemon's table
  write_text(root / "study.json", study.dump());
  const std::string cmd = std::string("'") + LIQSPH_CLI + "' study '" + (root / "study.json").string() +
                          "' --server http://127.0.0.1:" + std::to_string(d.port()) + " --out '" +
                          (root / "out").string() + "' > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const json fetched = json::parse(read_text(root / "out" / "study.json"));
  ASSERT_EQ(fetched["members"].size(), 2u);
  EXPECT_EQ(fetched["members"][0]["quantities"], t["members"][0]["quantities"]);
  // and the OGC dismiss at /jobs/{jobID} dismisses the study (it answered 404 no-such-job)
  const auto dismissed = d.del("/jobs/" + id);
  EXPECT_EQ(dismissed.status, 200) << dismissed.body;
  EXPECT_EQ(dismissed.json()["status"], "dismissed");
  EXPECT_EQ(d.get("/studies/" + id).status, 410);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}

}  // namespace

// GET /studies/{id}/events: each member's completion with its table row, ids fixed by the
// order the members finished, then "end" with the analysis; Last-Event-ID replays the rest.
TEST(Studies, TheEventStreamCarriesEveryMembersRowThenTheAnalysis) {
  auto root = make_temp_dir("studies-events");
  Daemon d(root);
  auto r = d.post("/studies", json::parse(source_file("studies/couette-refine.json")).dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string id = r.json()["studyID"];
  EXPECT_NE(r.body.find("/studies/" + id + "/events"), std::string::npos);  // linked as its monitor
  const auto stream = d.get("/studies/" + id + "/events");  // ends by itself after "end"
  ASSERT_EQ(stream.status, 200);
  EXPECT_EQ(stream.header("content-type"), "text/event-stream; charset=utf-8");
  std::vector<SseEvent> members, ends;
  for (const auto& e : parse_sse(stream.body)) {
    if (e.event == "member") members.push_back(e);
    if (e.event == "end") ends.push_back(e);
  }
  ASSERT_EQ(members.size(), 3u) << stream.body;
  ASSERT_EQ(ends.size(), 1u) << stream.body;
  for (std::size_t k = 0; k < members.size(); ++k) {
    EXPECT_EQ(members[k].id, static_cast<long>(k + 1));
    const json m = json::parse(members[k].data);
    EXPECT_EQ(m["status"], "successful");
    EXPECT_TRUE(m["row"]["quantities"]["linf_error_t0.1"].is_number()) << m.dump();
  }
  EXPECT_EQ(ends[0].id, 4);
  const json end = json::parse(ends[0].data);
  EXPECT_EQ(end["status"], "successful");
  bool order = false;
  for (const json& a : end["analysis"])
    if (a["quantity"] == "linf_error_t0.1") order = a["observed_order"].get<double>() > 1.7;
  EXPECT_TRUE(order) << end.dump();

  // a reconnect after the first completion replays the other two and the end
  const auto replay = parse_sse(d.get("/studies/" + id + "/events", {{"Last-Event-ID", "1"}}).body);
  std::vector<long> ids;
  for (const auto& e : replay)
    if (e.id > 0) ids.push_back(e.id);
  EXPECT_EQ(ids, (std::vector<long>{2, 3, 4}));
  EXPECT_EQ(json::parse(replay.back().data)["status"], "successful");
  EXPECT_EQ(d.get("/studies/" + id + "/events", {{"Last-Event-ID", "x"}}).status, 400);
  EXPECT_EQ(d.get("/studies/0123/events").status, 404);
}

// Dismissing a study whose members have finished keeps the stream's numbering: each id
// names the member that finished in that place. Dismissal took each job's finish time as its
// own, in member order, which renumbered a study whose members finished in another order.
// Member 0 here runs three times as long as member 1, so member 1 finishes first.
TEST(Studies, DismissingAFinishedStudyKeepsTheOrderItsMembersFinishedIn) {
  auto root = make_temp_dir("studies-dismiss-order");
  Daemon d(root);
  json base = tiny_case(0.02);
  base["output"]["snapshot_times"] = json::array({0.0});
  json study{
      {"base", base},
      {"axes", json::array({json{{"name", "end"}, {"pointer", "/numerics/end_time"}, {"values", {0.06, 0.02}}}})}};
  auto r = d.post("/studies", study.dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string id = r.json()["studyID"];
  auto member_order = [&] {
    std::vector<long> order;
    for (const auto& e : parse_sse(d.get("/studies/" + id + "/events").body))
      if (e.event == "member") order.push_back(json::parse(e.data)["member"].get<long>());
    return order;
  };
  const std::vector<long> finished = member_order();  // the stream ends once both have
  ASSERT_EQ(finished, (std::vector<long>{1, 0})) << "the shorter member must finish first";
  ASSERT_EQ(d.del("/studies/" + id).status, 200);
  EXPECT_EQ(member_order(), finished);
  EXPECT_EQ(d.terminate(), 0);
  fs::remove_all(root);
}
