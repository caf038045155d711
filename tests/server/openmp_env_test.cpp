// Full speed whatever the environment (issue 11 §1, issue 15): liqsph and liqsphd make idle
// OpenMP threads spin a bounded 1000 times, then sleep (GOMP_SPINCOUNT=1000, where libgomp's
// own default spins 300000 times), unless the user chose otherwise, and the daemon
// sizes its workers by the cores it may run on. libgomp reads its environment when it is
// loaded, so the check is what libgomp itself reports (OMP_DISPLAY_ENV=verbose prints its
// settings at load; after the programs' restart, the last block is the one that runs).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "shell.hpp"

namespace {

// stdout and stderr
svctest::ShellOutcome run(const std::string& cmd) { return svctest::run_shell(cmd + " 2>&1"); }

// The value libgomp reports last for `name`, e.g. GOMP_SPINCOUNT -> "0".
std::string last_setting(const std::string& text, const std::string& name) {
  const auto at = text.rfind("  " + name + " = '");
  if (at == std::string::npos) return "";
  const auto from = at + name.size() + 6;
  return text.substr(from, text.find('\'', from) - from);
}

const char* kClean = "env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_DISPLAY_ENV=verbose ";

}  // namespace

TEST(OpenMpEnv, BothProgramsBoundTheSpinOfIdleThreadsByDefault) {
  for (const std::string bin : {LIQSPH_CLI, LIQSPHD_BIN}) {
    const auto o = run(kClean + ("'" + bin + "' --version"));
    ASSERT_EQ(o.exit_code, 0) << o.out;
    // libgomp's own default spins 300000 times before it sleeps; liqsph's 1000 (libgomp
    // then reports the policy as passive: it sleeps once the spin is over)
    EXPECT_EQ(last_setting(o.out, "GOMP_SPINCOUNT"), "1000") << bin << "\n" << o.out;
    EXPECT_EQ(last_setting(o.out, "OMP_WAIT_POLICY"), "PASSIVE") << bin;
  }
}

TEST(OpenMpEnv, TheUsersChoiceIsKept) {
  const auto active = run(std::string("env -u GOMP_SPINCOUNT OMP_WAIT_POLICY=active OMP_DISPLAY_ENV=verbose '") +
                          LIQSPH_CLI + "' --version");
  EXPECT_EQ(last_setting(active.out, "OMP_WAIT_POLICY"), "ACTIVE") << active.out;
  EXPECT_NE(last_setting(active.out, "GOMP_SPINCOUNT"), "0") << active.out;
  const auto spin = run(std::string("env -u OMP_WAIT_POLICY GOMP_SPINCOUNT=1234 OMP_DISPLAY_ENV=verbose '") +
                        LIQSPH_CLI + "' --version");
  EXPECT_EQ(last_setting(spin.out, "GOMP_SPINCOUNT"), "1234") << spin.out;
}

TEST(OpenMpEnv, TheRestartKeepsTheArguments) {
  const auto o = run(kClean + std::string("'") + LIQSPH_CLI + "' validate '" + LIQSPH_SOURCE_DIR +
                     "/cases/poiseuille.json'");
  EXPECT_EQ(o.exit_code, 0) << o.out;
  EXPECT_NE(o.out.find("valid case"), std::string::npos) << o.out;
  EXPECT_EQ(last_setting(o.out, "GOMP_SPINCOUNT"), "1000") << o.out;
}

TEST(OpenMpEnv, TheDaemonCountsTheCoresItMayRunOn) {
  if (run("taskset -c 0 true").exit_code != 0) GTEST_SKIP() << "taskset not available";
  const auto dir = std::filesystem::temp_directory_path() / ("liqsphd-omp-" + std::to_string(::getpid()));
  // Pinned to one core, the default is one thread per worker, whatever the machine has;
  // asking for more workers than that core is refused, not oversubscribed.
  const auto pinned = run("timeout -s TERM 3 taskset -c 0 '" + std::string(LIQSPHD_BIN) + "' --port 0 --data-dir '" +
                          dir.string() + "'");
  EXPECT_NE(pinned.out.find("1 worker(s) x 1 thread(s)"), std::string::npos) << pinned.out;
  const auto two = run("taskset -c 0 '" + std::string(LIQSPHD_BIN) + "' --port 0 --workers 2 --data-dir '" +
                       dir.string() + "'");
  EXPECT_EQ(two.exit_code, 2) << two.out;
  EXPECT_NE(two.out.find("exceeds cores = 1"), std::string::npos) << two.out;
  std::filesystem::remove_all(dir);
}
