// A shipped case by name with a merge patch (issue 11 §2): POST /jobs and POST /estimate
// take {"case": NAME, "patch": {...}}, the stored case is the patched one, a bad name or
// patch is a 422 naming /case or /patch that stores nothing; the CLI does the same with
// `liqsph run|validate NAME --set NAME=VALUE`.
#include <gtest/gtest.h>

#include <algorithm>

#include "daemon.hpp"
#include "shell.hpp"

using namespace svctest;
using nlohmann::json;

namespace {

TEST(CasesByName, AShippedCaseRunsWithAShorterEndTime) {
  auto root = make_temp_dir("by-name");
  Daemon d(root);
  auto r = d.post("/jobs", R"({"case": "poiseuille", "patch": {"numerics": {"end_time": 0.05},
                               "output": {"snapshot_times": {"every": 0.025}}}})");
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string id = r.json()["jobID"];
  EXPECT_EQ(r.json()["case_name"], "poiseuille");
  const json done = d.wait_done(id, 120);
  EXPECT_EQ(done["status"], "successful") << done.dump();
  EXPECT_NEAR(done["summary"]["time"].get<double>(), 0.05, 1e-9);
  EXPECT_EQ(d.get("/jobs/" + id + "/results/snapshots").json()["snapshots"].size(), 3u);  // 0, 0.025, 0.05
  // its views: the profile probe (a vertical line) against height, the centre's history
  const json plots = d.get("/jobs/" + id + "/results/plots").json()["plots"];
  std::vector<std::string> names;
  for (const json& p : plots) names.push_back(p["name"]);
  EXPECT_NE(std::find(names.begin(), names.end(), "profile-velocity_x"), names.end()) << plots.dump();
  EXPECT_NE(std::find(names.begin(), names.end(), "centre-velocity-history"), names.end()) << plots.dump();
  const auto svg = d.get("/jobs/" + id + "/results/plots/profile-velocity_x.svg");
  EXPECT_EQ(svg.status, 200);
  EXPECT_EQ(svg.body.rfind("<svg", 0), 0u);
  EXPECT_EQ(d.get("/jobs/" + id + "/results/plots/nothing.svg").status, 404);
  // a line probe's samples carry where they sit, in JSON and in the CSV's header
  const json profile = d.get("/jobs/" + id + "/results/probes/profile").json();
  ASSERT_EQ(profile["coordinates"].size(), 40u) << profile.dump().substr(0, 300);
  EXPECT_NEAR(profile["coordinates"][0][1].get<double>(), 1.25e-5, 1e-12);
  EXPECT_NEAR(profile["coordinates"][39][1].get<double>(), 9.875e-4, 1e-12);
  const auto pcsv = d.get("/jobs/" + id + "/results/probes/profile.csv");
  EXPECT_NE(pcsv.body.find("velocity_x[0]@x=0.00025;y=1.25e-05"), std::string::npos) << pcsv.body.substr(0, 300);
  // the last snapshot as CSV and VTU: one row (point) per particle, every field
  const json snap = d.get("/jobs/" + id + "/results/snapshots/2").json();
  const std::size_t n = snap["count"].get<std::size_t>();
  const auto csv = d.get("/jobs/" + id + "/results/snapshots/2?format=csv");
  ASSERT_EQ(csv.status, 200) << csv.body.substr(0, 300);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.body.begin(), csv.body.end(), '\n')), n + 1);
  // a 2D case: its header names x and y, and as many columns as each row has values
  EXPECT_EQ(csv.body.rfind("x,y,", 0), 0u) << csv.body.substr(0, 200);
  const std::string header = csv.body.substr(0, csv.body.find('\n'));
  const std::size_t row_end = csv.body.find('\n', header.size() + 1);
  const std::string first_row = csv.body.substr(header.size() + 1, row_end - header.size() - 1);
  EXPECT_EQ(header.find(",z,"), std::string::npos) << header;
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(first_row.begin(), first_row.end(), ','))
      << header << "\n" << first_row;
  EXPECT_NE(header.find("velocity_x,velocity_y"), std::string::npos);
  const auto vtu = d.get("/jobs/" + id + "/results/snapshots/2?format=vtu");
  ASSERT_EQ(vtu.status, 200);
  EXPECT_NE(vtu.body.find("NumberOfPoints=\"" + std::to_string(n) + "\""), std::string::npos);
  EXPECT_NE(vtu.body.find("Name=\"velocity\" NumberOfComponents=\""), std::string::npos);
  EXPECT_NE(vtu.body.find("</VTKFile>"), std::string::npos);
  EXPECT_EQ(d.get("/jobs/" + id + "/results/snapshots/2?format=xls").status, 400);

  r = d.post("/estimate", R"({"case": "poiseuille", "patch": {"numerics": {"end_time": 0.5}}})");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_NEAR(r.json()["steps"].get<double>(), 5000, 1);

  for (const auto& [body, pointer] : {std::pair{R"({"case": "no-such-case"})", "/case"},
                                      std::pair{R"({"case": "poiseuille", "patch": 3})", "/patch"},
                                      std::pair{R"({"case": "poiseuille", "patch": {"spacing": -1}})", "/spacing"}}) {
    r = d.post("/jobs", body);
    EXPECT_EQ(r.status, 422) << body << " " << r.body;
    std::string quoted = "\"";  // built by appends: GCC 12's -Wrestrict misfires on "\"" + std::string
    quoted.append(pointer).append("\"");
    EXPECT_NE(r.body.find(quoted), std::string::npos) << r.body;
  }
  EXPECT_EQ(d.get("/jobs").json()["jobs"].size(), 1u);  // nothing stored by the refusals
  // GET /cases: each case with what it is and what it costs here
  const json cases = d.get("/cases").json()["cases"];
  bool seen = false;
  for (const json& c : cases) {
    EXPECT_FALSE(c.contains("problem")) << c.dump();
    if (c["name"] != "poiseuille") continue;
    seen = true;
    EXPECT_NE(c["description"].get<std::string>().find("Table 3.1"), std::string::npos);
    EXPECT_EQ(c["cost"]["fluid_particles"], 800);
    EXPECT_NEAR(c["cost"]["particle_steps"].get<double>(), 8e6, 1);
    EXPECT_GT(c["cost"]["wall_seconds"]["predicted"].get<double>(), 0);
    EXPECT_EQ(c["run"]["body"]["case"], "poiseuille");
  }
  EXPECT_TRUE(seen);
  // the OGC execute request takes the same inputs
  r = d.post("/processes/sph/execution", R"({"inputs": {"case": "poiseuille", "patch": {"numerics": {"end_time": 0.01}}}})");
  EXPECT_EQ(r.status, 201) << r.body;
}

TEST(CasesByName, TheCliRunsAShippedCaseWithSettings) {
  auto root = make_temp_dir("by-name-cli");
  const std::string cases = std::string(LIQSPH_SOURCE_DIR) + "/cases";
  auto r = run_shell(std::string(LIQSPH_CLI) + " validate poiseuille --cases-dir " + cases +
                     " --set numerics.end_time=0.3 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("3 times beyond end_time = 0.3 s"), std::string::npos) << r.out;
  r = run_shell(std::string(LIQSPH_CLI) + " run poiseuille --cases-dir " + cases + " --quiet --out " + (root / "out").string() +
                " --set numerics.end_time=0.02 --set output.snapshot_times='{\"every\": 0.01}' 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(fs::exists(root / "out" / "results.h5")) << r.out;
  r = run_shell(std::string(LIQSPH_CLI) + " plot " + (root / "out" / "results.h5").string() + " 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(fs::exists(root / "out" / "plots" / "profile-velocity_x.svg")) << r.out;
  r = run_shell(std::string(LIQSPH_CLI) + " validate no-such-case --cases-dir " + cases + " 2>&1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.out.find("no shipped case"), std::string::npos) << r.out;
  r = run_shell(std::string(LIQSPH_CLI) + " cases --cases-dir " + cases + " 2>&1");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("lateral-spreading-case1"), std::string::npos) << r.out;
}

// A resume on another thread count goes on, and says that it will not be bit for bit the
// uninterrupted run (core/sim/CHECKPOINTS.md): it went on silently. The finished run keeps
// the checkpoint it wrote on its way.
TEST(CasesByName, AResumeOnAnotherTeamSaysItIsNotBitForBit) {
  auto root = make_temp_dir("by-name-resume-team");
  const std::string cases = std::string(LIQSPH_SOURCE_DIR) + "/cases";
  const std::string ckpt = (root / "c.ckpt").string();
  const std::string run = std::string(LIQSPH_CLI) + " run poiseuille --cases-dir " + cases + " --quiet --out " +
                          (root / "out").string() + " --set numerics.end_time=0.002 --checkpoint " + ckpt;
  auto r = run_shell(run + " --threads 1 --checkpoint-every 0.000001 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ASSERT_TRUE(fs::exists(ckpt)) << r.out;
  const std::string warning = "warning: the checkpoint was written by a run on 1 thread(s); this one takes 2";
  r = run_shell(run + " --threads 2 --resume 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find(warning), std::string::npos) << r.out;
  r = run_shell(run + " --threads 1 --resume 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out.find("warning: the checkpoint was written"), std::string::npos) << r.out;
  // a checkpoint of another version of the case (another end time) is refused, with no word of a resume
  // that does not happen
  r = run_shell(run + " --set numerics.end_time=0.003 --threads 2 --resume 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("was written for another version of case 'poiseuille'"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("warning: the checkpoint was written"), std::string::npos) << r.out;
  fs::remove_all(root);
}

TEST(CasesByName, TheCliRefusesWhatItCannotRunBeforeItWritesAnything) {
  auto root = make_temp_dir("by-name-refusals");
  const std::string cases = std::string(LIQSPH_SOURCE_DIR) + "/cases";
  const std::string run = std::string(LIQSPH_CLI) + " run poiseuille --cases-dir " + cases + " --quiet --out " +
                          (root / "out").string() + " --set numerics.end_time=0.001";
  // a thread count that is not one, or past the case schema's 4096 (libgomp crashed on 99999)
  for (const char* bad : {"abc", "0", "-1", "2x", "4097", "99999"}) {
    const auto r = run_shell(run + " --threads " + bad + " 2>&1");
    EXPECT_EQ(r.exit_code, 1) << bad << ": " << r.out;
    std::string expected = "--threads takes a whole number from 1 to 4096, not '";
    expected.append(bad).append("'");
    EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
  }
  // a checkpoint interval that is not a number of seconds > 0 (std::atof took each as never)
  for (const char* bad : {"abc", "-1", "0", "nan", "5s"}) {
    const auto r =
        run_shell(run + " --checkpoint " + (root / "c.ckpt").string() + " --checkpoint-every " + bad + " 2>&1");
    EXPECT_EQ(r.exit_code, 1) << bad << ": " << r.out;
    std::string expected = "--checkpoint-every takes the wall-clock seconds between checkpoints, a number > 0, not '";
    expected.append(bad).append("'");
    EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
  }
  // --resume without the checkpoint it would resume from: said so, above the usage
  {
    const auto r = run_shell(run + " --resume 2>&1");
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("--resume needs --checkpoint FILE: the checkpoint to resume from"), std::string::npos)
        << r.out;
  }
  auto r = run_shell("OMP_NUM_THREADS=99999 " + run + " 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("OpenMP would start 99999 threads (OMP_NUM_THREADS); a run takes at most 4096"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(root / "out")) << "refused before its output was made";
  // an OMP_NUM_THREADS libgomp cannot read: it warned and took every core; refused, naming it
  const std::string libgomp_refuses = "libgomp: Invalid value for environment variable OMP_NUM_THREADS";
  for (const char* bad : {"abc", "0", "2x", "4,", "-2"}) {
    r = run_shell(std::string("OMP_NUM_THREADS='") + bad + "' " + run + " 2>&1");
    EXPECT_EQ(r.exit_code, 1) << bad << ": " << r.out;
    EXPECT_NE(r.out.find(libgomp_refuses), std::string::npos) << "libgomp reads " << bad << ": " << r.out;
    EXPECT_NE(r.out.find(std::string("error: OMP_NUM_THREADS='") + bad + "' is not a thread count"), std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(root / "out")) << bad;
  }
  // what libgomp reads is taken: a list (the outer team first), spaces around the numbers, a sign
  for (const char* good : {" 1 , 1", "+1"}) {
    r = run_shell(std::string("OMP_NUM_THREADS='") + good + "' " + run + " 2>&1");
    EXPECT_EQ(r.exit_code, 0) << good << ": " << r.out;
    EXPECT_EQ(r.out.find("not a thread count"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find(libgomp_refuses), std::string::npos) << r.out;
    fs::remove_all(root / "out");
  }
  // a body smaller than one spacing: refused by validate, as by run, at the body's pointer
  r = run_shell(std::string(LIQSPH_CLI) + " validate dam-break --cases-dir " + cases + " --set spacing=1 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("/bodies/0: [too_small] body 'column' is smaller than one particle spacing"), std::string::npos)
      << r.out;
  // a setting without a value, and one into an array (a merge patch would replace /bodies
  // with an object): each named as a setting, with what to do instead
  r = run_shell(std::string(LIQSPH_CLI) + " validate dam-break --cases-dir " + cases + " --set spacing 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("--set spacing: 'spacing' is not NAME=VALUE (e.g. numerics.end_time=0.3)\n"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("\n\n"), std::string::npos) << r.out;
  r = run_shell(std::string(LIQSPH_CLI) + " validate dam-break --cases-dir " + cases +
                " --set 'bodies.0.box.min=[0,0]' 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("--set bodies.0.box.min=[0,0]: /bodies is an array, and a setting replaces an array whole "
                       "(JSON Merge Patch, RFC 7396): give all of it (--set 'bodies=[...]')"),
            std::string::npos)
      << r.out;
}

}  // namespace

TEST(CasesByName, TheCliSubmitsAShippedCaseAndListsTheJobs) {
  auto root = make_temp_dir("by-name-list");
  Daemon d(root);
  const std::string cli = std::string(LIQSPH_CLI) + " ", server = " --server http://127.0.0.1:" + std::to_string(d.port());
  const std::string cases = " --cases-dir " + std::string(LIQSPH_SOURCE_DIR) + "/cases";
  auto r = run_shell(cli + "submit poiseuille --set numerics.end_time=0.02" + cases + server + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto jobs = d.get("/jobs").json()["jobs"];
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(d.wait_done(jobs[0]["jobID"], 60)["status"], "successful");
  r = run_shell(cli + "list" + server + " 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("poiseuille"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(jobs[0]["jobID"].get<std::string>()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("successful"), std::string::npos) << r.out;
  // fetch: the result file, its sidecar and every probe's history as CSV
  r = run_shell(cli + "fetch " + jobs[0]["jobID"].get<std::string>() + " --out " + (root / "got").string() + server + " 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  for (const char* f : {"results.h5", "results.xdmf", "probes/centre.csv", "probes/profile.csv"})
    EXPECT_TRUE(fs::exists(root / "got" / f)) << f << "\n" << r.out;
  EXPECT_EQ(read_text(root / "got" / "probes" / "centre.csv").rfind("time,", 0), 0u);
  r = run_shell(cli + "list --status running" + server + " 2>&1");
  EXPECT_NE(r.out.find("no jobs"), std::string::npos) << r.out;
}
