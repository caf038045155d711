// Both programs answer --help, -h and --version with exit code 0 and text on stdout (issue
// 11 §1): `liqsphd --help` used to fail with "--help needs a value" and `liqsph --help`
// exited 1. A usage error still exits non-zero, on stderr.
#include <gtest/gtest.h>

#include <string>

#include "shell.hpp"

namespace {

// stdout only: help belongs there, so `liqsphd --help | less` works
svctest::ShellOutcome run(const std::string& args) { return svctest::run_shell(args + " 2>/dev/null"); }

const std::string kDaemon = std::string("'") + LIQSPHD_BIN + "'";
const std::string kCli = std::string("'") + LIQSPH_CLI + "'";

bool has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

}  // namespace

TEST(CliHelp, DaemonHelpAndShortHelpExitZeroWithUsage) {
  for (const char* flag : {"--help", "-h"}) {
    const auto o = run(kDaemon + " " + flag);
    EXPECT_EQ(o.exit_code, 0) << flag;
    EXPECT_TRUE(has(o.out, "usage: liqsphd")) << flag << ": " << o.out;
    EXPECT_TRUE(has(o.out, "--data-dir")) << o.out;
  }
}

TEST(CliHelp, DaemonHelpWinsOverOtherFlagsAndStartsNothing) {
  // Without the early answer this would start serving on a free port (and time out).
  const auto o = run("timeout 10 " + kDaemon + " --port 0 --data-dir /nonexistent/liqsphd --help");
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_TRUE(has(o.out, "usage: liqsphd")) << o.out;
}

TEST(CliHelp, DaemonTakesHelpAsAValueWhereAFlagNeedsOne) {
  // `--token --help` gives the token the text "--help" (a bad token), not a help request.
  const auto o = run("timeout 10 " + kDaemon + " --port 0 --token --help");
  EXPECT_EQ(o.exit_code, 2);
}

TEST(CliHelp, DaemonVersion) {
  const auto o = run(kDaemon + " --version");
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_TRUE(has(o.out, "liqsphd ")) << o.out;
  EXPECT_FALSE(has(o.out, "unknown")) << o.out;
}

TEST(CliHelp, DaemonBadFlagStillFails) {
  const auto o = run("timeout 10 " + kDaemon + " --no-such-setting 1");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_TRUE(o.out.empty()) << o.out;
}

TEST(CliHelp, CliHelpExitsZero) {
  for (const char* flag : {"--help", "-h", "help", "run --help", "submit --help", "status -h"}) {
    const auto o = run(kCli + " " + flag);
    EXPECT_EQ(o.exit_code, 0) << flag;
    EXPECT_TRUE(has(o.out, "usage: liqsph")) << flag << ": " << o.out;
  }
}

TEST(CliHelp, CliVersion) {
  const auto o = run(kCli + " --version");
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_TRUE(has(o.out, "liqsph ")) << o.out;
  EXPECT_FALSE(has(o.out, "unknown")) << o.out;
}

TEST(CliHelp, CliUsageErrorExitsOneOnStderr) {
  for (const char* args : {"", "frobnicate x.json", "run"}) {
    const auto o = run(kCli + " " + args);
    EXPECT_EQ(o.exit_code, 1) << args;
    EXPECT_TRUE(o.out.empty()) << args << ": " << o.out;
  }
}

// `liqsph schema` prints the completed case schema (api/registry_schema.hpp): the rheology
// models' parameters are in it, though schemas/case.schema.json does not spell them.
TEST(CliHelp, CliSchemaPrintsTheCompletedSchema) {
  const auto o = run(kCli + " schema");
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_TRUE(has(o.out, "\"$schema\": \"http://json-schema.org/draft-07/schema#\"")) << o.out.substr(0, 200);
  EXPECT_TRUE(has(o.out, "\"reference_shear_rate\"")) << "pseudo_plastic's block is missing";
  EXPECT_TRUE(has(o.out, "\"generalized_adami\""));
}
