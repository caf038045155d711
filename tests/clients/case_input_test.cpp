// `liqsph run|validate CASE` reads an acceleration record named by file (issue 13 §2): the
// CLI inlines it as csv, relative to the case file, and the service never reads files.
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "clients/cli/case_input.hpp"

namespace {

namespace fs = std::filesystem;

struct Folder {
  fs::path path = fs::temp_directory_path() / ("liqsph-case-input-" + std::to_string(::getpid()));
  Folder() { fs::create_directories(path / "records"); }
  ~Folder() { fs::remove_all(path); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path / name) << text; }
};

const char* kCase = R"({
  "name": "shaken-by-record", "dimension": 2, "spacing": 0.05,
  "domain": {"min": [-0.3, -0.3], "max": [1.3, 1.0]},
  "materials": {"water": {"density": 1000, "sound_speed": 20}},
  "bodies": [{"name": "w", "kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [1, 0.5]}}],
  "physics": {"gravity": [0, -9.81],
              "base_shaking": {"record": {"file": "records/motion.csv", "units": {"acceleration": "g"}}}},
  "numerics": {"end_time": 1.0}
})";

TEST(CaseInput, ARecordFileIsReadBesideTheCaseAndSentAsCsv) {
  Folder f;
  f.write("case.json", kCase);
  f.write("records/motion.csv", "t,ax,ay\n0,0,0\n0.01,0.1,0\n0.02,0,0\n");
  std::string error;
  const auto in = liqsph::cli::load_case_input((f.path / "case.json").string(), {}, "", error);
  ASSERT_TRUE(in) << error;
  const auto doc = nlohmann::json::parse(in->text);
  const auto& record = doc["physics"]["base_shaking"]["record"];
  EXPECT_FALSE(record.contains("file"));
  EXPECT_EQ(record["csv"], "t,ax,ay\n0,0,0\n0.01,0.1,0\n0.02,0,0\n");
  const auto spec = liqsph::api::parse_case(in->text);
  ASSERT_TRUE(spec.base_shaking);
  EXPECT_NEAR(spec.base_shaking->record.acceleration[1][0], 0.980665, 1e-12);
  // a problem in the csv the CLI made of the file is said of the file
  EXPECT_EQ(liqsph::cli::violation_pointer(*in, "/physics/base_shaking/record/csv"),
            "/physics/base_shaking/record/file (records/motion.csv)");
  EXPECT_EQ(liqsph::cli::violation_pointer(*in, "/physics/gravity"), "/physics/gravity");
}

TEST(CaseInput, AMissingRecordFileIsNamedWithItsPointer) {
  Folder f;
  f.write("case.json", kCase);
  std::string error;
  const auto in = liqsph::cli::load_case_input((f.path / "case.json").string(), {}, "", error);
  EXPECT_FALSE(in);
  EXPECT_NE(error.find("/physics/base_shaking/record/file: cannot read 'records/motion.csv'"), std::string::npos) << error;
  // a folder is no record either
  auto doc = nlohmann::json::parse(kCase);
  doc["physics"]["base_shaking"]["record"]["file"] = "records";
  f.write("folder.json", doc.dump());
  EXPECT_FALSE(liqsph::cli::load_case_input((f.path / "folder.json").string(), {}, "", error));
  EXPECT_NE(error.find("a folder"), std::string::npos) << error;
}

}  // namespace
