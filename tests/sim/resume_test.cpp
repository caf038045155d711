// run_case with checkpoints: a run suspended and resumed (once, twice, after a crash that
// left a damaged `.partial`, after a real SIGKILL) writes the same result file as a run
// that never stopped: every snapshot, probe series and attribute equal bit for bit, the
// same XDMF text. Single-threaded (spec.threads = 1), where the solver is deterministic.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/io/hdf5_writer.hpp"
#include "core/sim/checkpoint.hpp"
#include "core/sim/run.hpp"
#include "core/vec.hpp"
#include "tests/sim/h5_dump.hpp"
#include "tests/sim/scratch_dir.hpp"
#include "tests/validation/case_files.hpp"
#include "tests/validation/memory_sink.hpp"

namespace liqsph {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

// Dam break cut to 300 fixed steps of 1e-4 s: 1600 fluid + 260 wall particles, LJ walls,
// artificial viscosity, three probe kinds, snapshots between and at the end.
CaseSpec dam_break() {
  CaseSpec spec = testing::load_case("dam-break.json");
  spec.threads = 1;
  spec.end_time = 0.03;
  spec.output.snapshot_times = {0.0, 0.01, 0.025, 0.03};
  return spec;
}

// Poiseuille with the adaptive time step (clamped onto the snapshot times), the stress
// form of viscosity (per-particle strain rates) and a line probe: 800 fluid particles.
CaseSpec poiseuille_adaptive() {
  CaseSpec spec = testing::load_case("poiseuille.json");
  spec.threads = 1;
  spec.time_step.adaptive = true;
  spec.viscosity = ViscosityForm::Stress;
  spec.end_time = 0.012;
  spec.output.snapshot_times = {0.0031, 0.0077, 0.012};
  spec.output.probe_interval = 0.0005;
  return spec;
}

// True at the n-th poll (0-based) of this session: run_case polls once before every step,
// so a fresh run is then suspended after n steps.
std::function<bool()> suspend_on_poll(long n) {
  auto polls = std::make_shared<long>(0);
  return [polls, n] { return (*polls)++ == n; };
}

RunSummary run_into(const fs::path& dir, const CaseSpec& spec, const RunControl& control = {}) {
  io::Hdf5ResultWriter writer(dir);
  return run_case(spec, writer, {}, 1.0, control);
}

// Equal result files, except what measures wall time or counts resumes.
void expect_same_results(const fs::path& a, const fs::path& b) {
  auto A = testing::dump_h5(a / "results.h5"), B = testing::dump_h5(b / "results.h5");
  for (auto* m : {&A, &B})
    for (const char* k : {"/run@wall_seconds", "/run@cpu_seconds", "/run@particle_steps_per_second",
                          "/run@resume_count", "/run@resumed", "/run@resumed_from_time", "/run@checkpoints_written",
                          "/run@checkpoint_seconds", "/run/modules/seconds"})
      ASSERT_EQ(m->erase(k), 1u) << k;
  ASSERT_EQ(A.size(), B.size());
  std::size_t compared = 0;
  for (const auto& [key, value] : A) {
    const auto it = B.find(key);
    ASSERT_NE(it, B.end()) << key;
    EXPECT_TRUE(value == it->second) << key << " differs";
    ++compared;
  }
  EXPECT_GT(compared, 30u);
  // The sidecars name their own folder's results.h5 by absolute path (xdmf_writer.hpp):
  // equal but for that folder.
  auto sidecar = [](const fs::path& dir) {
    std::string text = testing::slurp_file(dir / "results.xdmf");
    const std::string own = fs::absolute(dir / "results.h5").lexically_normal().string();
    for (auto at = text.find(own); at != std::string::npos; at = text.find(own, at)) text.replace(at, own.size(), "H5");
    return text;
  };
  EXPECT_NE(sidecar(a).find(">H5:/connectivity<"), std::string::npos);
  EXPECT_EQ(sidecar(a), sidecar(b));
}

// The uninterrupted reference run of `spec` in `dir`.
RunSummary reference(const fs::path& dir, const CaseSpec& spec) {
  const RunSummary s = run_into(dir, spec);
  EXPECT_EQ(s.outcome, RunOutcome::Completed) << s.reason;
  EXPECT_FALSE(s.resumed);
  return s;
}

// `spec` run in `dir` with a checkpoint, suspended at the n-th poll and resumed to the end;
// `control` returns the checkpoint path for tests that read it.
RunSummary suspended_and_resumed(const fs::path& dir, const CaseSpec& spec, long n, RunControl* control = nullptr) {
  RunControl c;
  c.checkpoint_path = dir.parent_path() / (dir.filename().string() + ".ckpt");
  c.suspend_requested = suspend_on_poll(n);
  EXPECT_EQ(run_into(dir, spec, c).outcome, RunOutcome::Suspended);
  c.resume_from = c.checkpoint_path;
  c.suspend_requested = {};
  const RunSummary s = run_into(dir, spec, c);
  EXPECT_EQ(s.outcome, RunOutcome::Completed) << s.reason;
  if (control) *control = c;
  return s;
}

TEST(Resume, DamBreakSuspendedTwiceEqualsUninterruptedRun) {
  const ScratchDir dir("dam");
  const CaseSpec spec = dam_break();
  const RunSummary a = reference(dir / "a", spec);
  ASSERT_EQ(a.steps, 300);
  const auto A = testing::dump_h5(dir / "a" / "results.h5");
  ASSERT_EQ(A.count("/snapshots/000003/velocity"), 1u);
  ASSERT_EQ(A.at("/probes/toe/time").substr(0, 4), "(31)");  // t = 0 and every 1 ms

  RunControl c;
  c.checkpoint_path = dir / "b.ckpt";
  // Step 37: the particles have moved since the last reorder by cell, so the restored arrays
  // are out of cell order.
  c.suspend_requested = suspend_on_poll(37);
  const RunSummary b1 = run_into(dir / "b", spec, c);
  ASSERT_EQ(b1.outcome, RunOutcome::Suspended) << b1.reason;
  EXPECT_EQ(b1.steps, 37);
  EXPECT_EQ(b1.checkpoints_written, 1);
  EXPECT_EQ(b1.checkpoint_bytes, fs::file_size(c.checkpoint_path));
  EXPECT_TRUE(fs::exists(dir / "b" / "results.h5.partial"));  // not finished
  EXPECT_FALSE(fs::exists(dir / "b" / "results.h5"));

  c.resume_from = c.checkpoint_path;
  c.suspend_requested = suspend_on_poll(113);  // -> step 150, after a snapshot
  const RunSummary b2 = run_into(dir / "b", spec, c);
  ASSERT_EQ(b2.outcome, RunOutcome::Suspended) << b2.reason;
  EXPECT_EQ(b2.steps, 150);
  EXPECT_TRUE(b2.resumed);
  EXPECT_EQ(b2.resumed_from_step, 37);

  c.suspend_requested = {};
  const RunSummary b3 = run_into(dir / "b", spec, c);
  ASSERT_EQ(b3.outcome, RunOutcome::Completed) << b3.reason;
  EXPECT_TRUE(b3.resumed);
  EXPECT_EQ(b3.resumed_from_step, 150);
  EXPECT_NEAR(b3.resumed_from_time, 150 * 1e-4, 1e-12);  // a sum of 150 dt
  EXPECT_EQ(b3.resume_count, 2);
  EXPECT_EQ(b3.time, a.time);
  EXPECT_EQ(b3.steps, a.steps);
  EXPECT_EQ(b3.peak_density_deviation, a.peak_density_deviation);
  EXPECT_EQ(b3.peak_speed, a.peak_speed);
  ASSERT_EQ(b3.modules.size(), a.modules.size());
  for (std::size_t m = 0; m < a.modules.size(); ++m) EXPECT_EQ(b3.modules[m].calls, a.modules[m].calls) << a.modules[m].name;
  EXPECT_FALSE(fs::exists(dir / "b" / "results.h5.partial"));
  expect_same_results(dir / "a", dir / "b");
  const std::string resumes = testing::dump_h5(dir / "b" / "results.h5").at("/run@resume_count");
  std::int64_t count = 0;
  ASSERT_EQ(resumes.size(), 2u + 8u);  // "()" (a scalar) + one int64
  std::memcpy(&count, resumes.data() + 2, 8);
  EXPECT_EQ(count, 2);
}

// delta-SPH and particle shifting keep no state of their own across steps (the shift is
// recomputed from x, v, rho and dt each step): a resumed run stays bit-identical.
TEST(Resume, DensityDiffusionAndShiftingResumeBitIdentical) {
  const ScratchDir dir("dsph");
  CaseSpec spec = dam_break();
  spec.density_diffusion = DensityDiffusionSpec{DensityDiffusionForm::Fourtakas, 0.1};
  spec.shifting = ShiftingSpec{};
  const RunSummary a = reference(dir / "a", spec);
  const RunSummary b = suspended_and_resumed(dir / "b", spec, 37);
  ASSERT_EQ(b.outcome, RunOutcome::Completed) << b.reason;
  EXPECT_TRUE(b.resumed);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.peak_density_deviation, a.peak_density_deviation);
  ASSERT_EQ(b.modules.size(), a.modules.size());
  for (std::size_t m = 0; m < a.modules.size(); ++m) EXPECT_EQ(b.modules[m].calls, a.modules[m].calls) << a.modules[m].name;
  expect_same_results(dir / "a", dir / "b");
}

TEST(Resume, AdaptiveStressViscosityLineProbeEqualsUninterruptedRun) {
  const ScratchDir dir("poiseuille");
  const CaseSpec spec = poiseuille_adaptive();
  const RunSummary a = reference(dir / "a", spec);
  ASSERT_GT(a.steps, 100);
  RunControl c;
  const RunSummary b = suspended_and_resumed(dir / "b", spec, 61, &c);
  ASSERT_EQ(b.outcome, RunOutcome::Completed) << b.reason;
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.time, a.time);
  expect_same_results(dir / "a", dir / "b");
  // the per-particle strain rate is part of the checkpoint (the stress form needs it)
  CheckpointReader r(c.checkpoint_path);
  std::vector<Mat<2>> strain_rate;
  r.get_array("sim.particles.strain_rate", strain_rate);
  EXPECT_EQ(strain_rate.size(), 960u);
}

// The particle-steps/s leave out every session's set-up, the first one's settling included:
// a run resumed after its settling counted that settling as stepping time, and reported a
// fifth of its rate (found in a new user's trial, on this tank). The checkpoint carries the
// set-up so far (run.setup_seconds); the resumed rate's stepping time is then at most the
// whole wall time less it, where the old count left only the second session's set-up out.
TEST(Resume, TheRateLeavesOutTheSettlingOfTheSessionBefore) {
  const ScratchDir dir("settled");
  CaseSpec spec = testing::load_case("still-water-tank.json");
  spec.threads = 1;
  spec.end_time = 0.01;
  ASSERT_TRUE(spec.initial_settling.has_value());
  spec.initial_settling->duration = 0.2;  // s: hundreds of steps, next to a build of the tank
  RunControl c;
  c.checkpoint_path = dir / "c.ckpt";
  c.suspend_requested = suspend_on_poll(3);
  ASSERT_EQ(run_into(dir / "a", spec, c).outcome, RunOutcome::Suspended);
  double setup = 0, wall = 0;
  {
    CheckpointReader r(c.checkpoint_path);
    setup = r.get_f64("run.setup_seconds");
    wall = r.get_f64("run.wall_seconds");
  }
  EXPECT_GT(setup, 0.0);
  EXPECT_LT(setup, wall);
  c.resume_from = c.checkpoint_path;
  c.suspend_requested = {};
  const RunSummary s = run_into(dir / "a", spec, c);
  ASSERT_EQ(s.outcome, RunOutcome::Completed) << s.reason;
  ASSERT_GT(s.particle_steps_per_second, 0.0);
  const double stepping =
      static_cast<double>(s.fluid_particles) * static_cast<double>(s.steps) / s.particle_steps_per_second;
  EXPECT_LE(stepping, s.wall_seconds - setup + 1e-9)
      << "the first session's set-up (" << setup << " s) counted as stepping";
  EXPECT_GT(stepping, 0.0);
}

// The implicit viscosity solve on the Bingham channel (rheology, adaptive CFL dt = 0.01 s,
// memory reorders by cell): suspended at step 21 and resumed, the run is bit-identical,
// CG iteration counts in the results included. The CG is warm-started from v* - dt/2 a (the velocity before the half kick),
// a function of the checkpointed v and a, so the solve itself keeps no state.
TEST(Resume, ImplicitViscosityBinghamEqualsUninterruptedRun) {
  const ScratchDir dir("implicit");
  CaseSpec spec = testing::load_case("bingham-poiseuille.json");
  spec.threads = 1;
  spec.viscosity_solver = ViscositySolverSpec{ViscositySolver::Implicit, 1e-10, 2000};
  spec.end_time = 0.4;
  spec.output.snapshot_times = {0.1, 0.4};
  const RunSummary a = reference(dir / "a", spec);
  ASSERT_GT(a.steps, 30);
  EXPECT_TRUE(a.viscosity.implicit_solver);
  EXPECT_GT(a.viscosity.solver_iterations, a.steps);
  const RunSummary b = suspended_and_resumed(dir / "b", spec, 21);
  ASSERT_EQ(b.outcome, RunOutcome::Completed) << b.reason;
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.viscosity.solver_iterations, a.viscosity.solver_iterations);
  expect_same_results(dir / "a", dir / "b");
}

// A crash between checkpoints: the run dies (here by an exception, so the writer's
// destructor closes a `.partial` that is then damaged by hand, as kill -9 mid-write may
// leave it); resuming from the last checkpoint restores the result file of that moment.
TEST(Resume, AfterCrashWithDamagedPartialFileFromLastCheckpoint) {
  const ScratchDir dir("crash");
  const CaseSpec spec = dam_break();
  reference(dir / "a", spec);
  RunControl c;
  c.checkpoint_path = dir / "b.ckpt";
  c.checkpoint_every_steps = 100;
  auto polls = std::make_shared<long>(0);
  c.suspend_requested = [polls]() -> bool {
    if ((*polls)++ == 250) throw std::runtime_error("simulated crash");
    return false;
  };
  EXPECT_THROW(run_into(dir / "b", spec, c), std::runtime_error);
  const fs::path partial = dir / "b" / "results.h5.partial";
  ASSERT_TRUE(fs::exists(partial));
  fs::resize_file(partial, fs::file_size(partial) / 3);

  c.resume_from = c.checkpoint_path;
  c.suspend_requested = {};
  const RunSummary b = run_into(dir / "b", spec, c);
  ASSERT_EQ(b.outcome, RunOutcome::Completed) << b.reason;
  EXPECT_EQ(b.resumed_from_step, 200);
  EXPECT_EQ(b.checkpoints_written, 0);  // step 300 is the end: no checkpoint there
  expect_same_results(dir / "a", dir / "b");
}

// A real SIGKILL: a child process runs the case with a checkpoint every 50 steps and
// kills itself at step 230, in the middle of the run with the result file open.
TEST(Resume, AfterSigkillFromLastCheckpoint) {
  const ScratchDir dir("kill");
  const CaseSpec spec = dam_break();
  reference(dir / "a", spec);
  const fs::path ckpt = dir / "b.ckpt";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RunControl c;
    c.checkpoint_path = ckpt;
    c.checkpoint_every_steps = 50;
    auto polls = std::make_shared<long>(0);
    c.suspend_requested = [polls]() -> bool {
      if ((*polls)++ == 230) ::raise(SIGKILL);
      return false;
    };
    try {
      run_into(dir / "b", spec, c);
    } catch (...) {
    }
    ::_exit(3);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
  ASSERT_TRUE(fs::exists(dir / "b" / "results.h5.partial"));
  RunControl c;
  c.checkpoint_path = ckpt;
  c.resume_from = ckpt;
  const RunSummary b = run_into(dir / "b", spec, c);
  ASSERT_EQ(b.outcome, RunOutcome::Completed) << b.reason;
  EXPECT_EQ(b.resumed_from_step, 200);
  expect_same_results(dir / "a", dir / "b");
}

TEST(Resume, CheckpointOfAnotherCaseIsRefusedBeforeTouchingTheResults) {
  const ScratchDir dir("foreign");
  RunControl c;
  c.checkpoint_path = dir / "dam.ckpt";
  c.suspend_requested = suspend_on_poll(3);
  ASSERT_EQ(run_into(dir / "a", dam_break(), c).outcome, RunOutcome::Suspended);
  RunControl r;
  r.resume_from = c.checkpoint_path;
  try {
    run_into(dir / "b", poiseuille_adaptive(), r);
    FAIL() << "resumed a dam-break checkpoint as a Poiseuille run";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("was written for case 'dam-break'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "b" / "results.h5.partial"));
  // and a damaged checkpoint is refused as such
  fs::resize_file(c.checkpoint_path, fs::file_size(c.checkpoint_path) - 5);
  r.resume_from = c.checkpoint_path;
  try {
    run_into(dir / "c", dam_break(), r);
    FAIL() << "resumed from a truncated checkpoint";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

// A sink without checkpoint support (the default resume() = begin()) that lives through
// the suspend ends up with exactly the uninterrupted run's outputs.
TEST(Resume, InMemorySinkThroughSuspendGetsTheWholeRun) {
  const ScratchDir dir("memory");
  const CaseSpec spec = dam_break();
  testing::MemorySink a, b;
  run_case(spec, a);
  RunControl c;
  c.checkpoint_path = dir / "m.ckpt";
  c.suspend_requested = suspend_on_poll(121);
  ASSERT_EQ(run_case(spec, b, {}, 1.0, c).outcome, RunOutcome::Suspended);
  EXPECT_FALSE(b.finished);
  c.resume_from = c.checkpoint_path;
  c.suspend_requested = {};
  ASSERT_EQ(run_case(spec, b, {}, 1.0, c).outcome, RunOutcome::Completed);
  ASSERT_TRUE(b.finished);
  EXPECT_EQ(b.snapshot_times, a.snapshot_times);
  EXPECT_EQ(b.snapshot_positions, a.snapshot_positions);
  ASSERT_EQ(b.samples.size(), a.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(b.samples[i].probe, a.samples[i].probe);
    EXPECT_EQ(b.samples[i].time, a.samples[i].time);
    EXPECT_EQ(b.samples[i].values, a.samples[i].values);
  }
}

TEST(Resume, WallClockCadenceWritesCheckpointsAndCountsThem) {
  const ScratchDir dir("cadence");
  CaseSpec spec = dam_break();
  spec.end_time = 0.002;  // 20 steps
  RunControl c;
  c.checkpoint_path = dir / "w.ckpt";
  c.checkpoint_every_s = 1e-9;  // due before every step
  const RunSummary s = run_into(dir / "out", spec, c);
  ASSERT_EQ(s.outcome, RunOutcome::Completed);
  EXPECT_EQ(s.checkpoints_written, 20);
  EXPECT_GT(s.checkpoint_seconds, 0.0);
  EXPECT_EQ(s.checkpoint_bytes, fs::file_size(c.checkpoint_path));
  CheckpointReader r(c.checkpoint_path);
  EXPECT_EQ(r.get_i64("sim.steps"), 19);  // the last one, before the last step
  EXPECT_FALSE(fs::exists(dir / "w.ckpt.tmp"));

  RunControl bad;
  bad.suspend_requested = [] { return true; };
  EXPECT_THROW(run_into(dir / "bad", spec, bad), std::invalid_argument);
}

}  // namespace
}  // namespace liqsph
