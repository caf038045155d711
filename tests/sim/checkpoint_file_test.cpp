// The checkpoint file itself: every record kind round-trips; every per-particle array and
// the whole Simulation state come back bit for bit, and a restored Simulation steps on
// exactly as the original; damaged, truncated, foreign and mistyped files are refused with
// a message that says why.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/sim/checkpoint.hpp"
#include "core/sim/simulation.hpp"
#include "tests/sim/scratch_dir.hpp"
#include "tests/validation/case_files.hpp"
#include "tests/validation/scenes.hpp"

namespace liqsph {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

CaseSpec tiny_spec(const std::string& json = R"({"name":"tiny"})") {
  CaseSpec s;
  s.name = "tiny";
  s.dimension = 2;
  s.source_json = json;
  return s;
}

// The bytes of every array of a particle set, by name, in for_each_array order.
template <int D>
std::vector<std::pair<std::string, std::string>> array_bytes(ParticleSet<D>& P) {
  std::vector<std::pair<std::string, std::string>> out;
  P.for_each_array([&](const char* name, auto& a) {
    out.emplace_back(name, std::string(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(a[0])));
  });
  return out;
}

template <int D>
std::vector<std::pair<std::string, std::string>> array_bytes(const Simulation<D>& sim) {
  ParticleSet<D> copy = sim.particles();
  return array_bytes(copy);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "(no CheckpointError)";
}

void write_sample(const fs::path& path, double value = 2.5) {
  CheckpointWriter w(path, tiny_spec());
  w.put("a.double", value);
  w.put("a.int", std::int64_t{-42});
  w.put("a.text", std::string("hello\0world", 11));
  w.put_array("a.vec2", std::vector<Vec<2>>{Vec<2>(1, 2), Vec<2>(3, 4)});
  w.put_array("a.mat3", std::vector<Mat<3>>{Mat<3>::Identity() * 7.0});
  w.put_array("a.kind", std::vector<ParticleKind>{ParticleKind::Wall, ParticleKind::Fluid});
  w.put_array("a.empty", std::vector<double>{});
  const unsigned char raw[3] = {0, 255, 7};
  w.put_bytes("a.bytes", raw, 3);
  w.commit();
}

TEST(CheckpointFile, EveryRecordKindRoundTrips) {
  const ScratchDir dir("records");
  const fs::path path = dir / "c.ckpt";
  {
    std::ofstream(dir / "blob.bin", std::ios::binary) << std::string(3'000'000, 'x') << "end";
    CheckpointWriter w(path, tiny_spec());
    w.put("a.double", 2.5);
    w.put_file("a.file", dir / "blob.bin");  // bigger than the 1 MiB write buffer
    w.commit();
    EXPECT_FALSE(fs::exists(dir / "c.ckpt.tmp"));
  }
  CheckpointReader r(path);
  EXPECT_EQ(r.case_name(), "tiny");
  EXPECT_EQ(r.case_hash(), case_hash(R"({"name":"tiny"})"));
  EXPECT_EQ(r.dimension(), 2);
  EXPECT_EQ(r.get_f64("a.double"), 2.5);
  r.extract_file("a.file", dir / "restored.bin");
  EXPECT_EQ(testing::slurp_file(dir / "restored.bin"), std::string(3'000'000, 'x') + "end");

  write_sample(path);
  CheckpointReader s(path);
  EXPECT_EQ(s.get_f64("a.double"), 2.5);
  EXPECT_EQ(s.get_i64("a.int"), -42);
  EXPECT_EQ(s.get_string("a.text"), std::string("hello\0world", 11));
  std::vector<Vec<2>> v;
  s.get_array("a.vec2", v);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1], Vec<2>(3, 4));
  std::vector<Mat<3>> m;
  s.get_array("a.mat3", m);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0](2, 2), 7.0);
  EXPECT_EQ(m[0](0, 1), 0.0);
  std::vector<ParticleKind> k;
  s.get_array("a.kind", k);
  EXPECT_EQ(k, (std::vector<ParticleKind>{ParticleKind::Wall, ParticleKind::Fluid}));
  std::vector<double> e{1.0};
  s.get_array("a.empty", e);
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(s.get_bytes("a.bytes"), (std::vector<unsigned char>{0, 255, 7}));
  EXPECT_FALSE(s.has("a.missing"));
  EXPECT_NE(error_of([&] { s.get_f64("a.missing"); }).find("has no record 'a.missing'"), std::string::npos);
}

TEST(CheckpointFile, EveryParticleArrayRoundTripsBitForBit) {
  ParticleSet<3> P;
  const std::size_t n = 37;
  P.resize(n);
  P.strain_rate.assign(n, Mat<3>::Zero());
  P.shear_rate.assign(n, 0.0);
  P.strain.assign(n, Mat<3>::Zero());
  P.yield_stress.assign(n, 0.0);
  P.x_list.assign(n, Vec<3>::Zero());
  // Distinct, non-round values in every component of every array (kind: alternate).
  double value = 0.1;
  int counter = 0;
  P.for_each_array([&](const char*, auto& a) {
    for (auto& e : a) {
      using T = std::decay_t<decltype(e)>;
      if constexpr (std::is_same_v<T, ParticleKind>) e = ++counter % 2 ? ParticleKind::Wall : ParticleKind::Fluid;
      else if constexpr (std::is_arithmetic_v<T>) e = static_cast<T>(value += 1.37);
      else
        for (int c = 0; c < e.size(); ++c) e.data()[c] = (value += 0.013) * 1.000001;
    }
  });
  const ScratchDir dir("arrays");
  {
    CheckpointWriter w(dir / "p.ckpt", tiny_spec());
    P.for_each_array([&](const char* name, auto& a) { w.put_array(name, a); });
    w.commit();
  }
  ParticleSet<3> Q;  // empty: every array takes its size from the file
  CheckpointReader r(dir / "p.ckpt");
  Q.for_each_array([&](const char* name, auto& a) { r.get_array(name, a, {n}); });
  const auto a = array_bytes(P), b = array_bytes(Q);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first);
    EXPECT_FALSE(a[i].second.empty()) << a[i].first;
    EXPECT_EQ(a[i].second, b[i].second) << a[i].first;
  }
}

// A dam-break case cut short: 1600 fluid and 260 wall particles, fixed dt.
CaseSpec short_dam_break() {
  CaseSpec spec = testing::load_case("dam-break.json");
  spec.threads = 1;
  spec.end_time = 0.02;
  return spec;
}

template <int D>
void expect_same_state(const Simulation<D>& a, const Simulation<D>& b) {
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.last_dt(), b.last_dt());
  EXPECT_EQ(a.next_dt(), b.next_dt());
  EXPECT_EQ(std::memcmp(&a.monitors(), &b.monitors(), sizeof(MonitorValues)), 0);
  EXPECT_EQ(a.fluid_slots(), b.fluid_slots());
  for (std::int32_t id = 0; id < static_cast<std::int32_t>(a.particles().size()); ++id)
    ASSERT_EQ(a.slot_of(id), b.slot_of(id));
  const auto x = array_bytes(a), y = array_bytes(b);
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(x[i].second, y[i].second) << x[i].first;
}

template <int D>
void round_trip_and_continue(const CaseSpec& spec, int before, int after, bool crosses_reorder = false) {
  const ScratchDir dir("sim" + std::to_string(D));
  Simulation<D> original(spec);
  for (int s = 0; s < before; ++s) ASSERT_FALSE(original.step());
  {
    CheckpointWriter w(dir / "s.ckpt", spec);
    original.save_state(w);
    w.commit();
  }
  const long reorder_at_save = original.last_reorder_step();
  Simulation<D> restored(spec);
  CheckpointReader r(dir / "s.ckpt");
  r.require_case(spec);
  restored.load_state(r);
  expect_same_state(original, restored);
  EXPECT_EQ(restored.last_reorder_step(), reorder_at_save);
  const auto timings = restored.module_timings();
  ASSERT_EQ(timings.size(), original.module_timings().size());
  for (std::size_t m = 0; m < timings.size(); ++m) EXPECT_EQ(timings[m].calls, original.module_timings()[m].calls);
  for (int s = 0; s < after; ++s) {
    ASSERT_FALSE(original.step());
    ASSERT_FALSE(restored.step());
  }
  expect_same_state(original, restored);
  EXPECT_EQ(restored.last_reorder_step(), original.last_reorder_step());
  EXPECT_GT(original.particles().disp[original.fluid_slots()[0]].norm(), 0.0);  // it did move
  if (crosses_reorder) {
    std::printf("last reorder at step %ld when saved, %ld at the end\n", reorder_at_save, original.last_reorder_step());
    EXPECT_GT(original.last_reorder_step(), before) << "no reorder after the resume";
    // the reorder comes where an epoch ends, so off the old cadence of every 16th step,
    // which a checkpoint without sim.last_reorder_step falls back to
    EXPECT_NE(reorder_at_save, before - before % 16);
  }
}

// Saved at step 23, early in the column's fall, and at step 300, where its epochs end every
// few steps and the last reorder came where one ended; the 60 steps after cross the next
// reorder, which permutes the restored arrays exactly as the original's.
TEST(SimulationState, DamBreakRestoredStepsOnBitIdentically) {
  round_trip_and_continue<2>(short_dam_break(), 23, 40);
  round_trip_and_continue<2>(short_dam_break(), 300, 60, true);
}

// 3D, adaptive dt (from the restored monitors), Morris viscosity, LJ walls, periodic y.
TEST(SimulationState, ThreeDimensionalAdaptiveRestoredStepsOnBitIdentically) {
  CaseSpec spec = testing::column_3d(0.05, 0.05, 0.01, 0.1, false);
  spec.threads = 1;
  spec.source_json = R"({"name":"dam-break-3d-test"})";
  round_trip_and_continue<3>(spec, 19, 30);
}

// Bingham with recovery of rigidity (eq. 4.4): the accumulated strain tensor is history the
// next steps read; gamma_c is lowered so the short run already sits on the recovered branch.
TEST(SimulationState, AccumulatedStrainOfRecoveryRestoresBitIdentically) {
  CaseSpec spec = testing::load_case("lateral-spreading-case3-model1.json");
  spec.threads = 1;
  spec.materials[0].rheology->recovery->critical_strain = 1e-5;
  round_trip_and_continue<2>(spec, 37, 30);
  Simulation<2> sim(spec);
  for (int s = 0; s < 40; ++s) ASSERT_FALSE(sim.step());
  double gamma_max = 0;
  for (auto i : sim.fluid_slots()) gamma_max = std::max(gamma_max, std::sqrt(0.5 * sim.particles().strain[i].squaredNorm()));
  EXPECT_GT(gamma_max, 1e-5);  // the strain history is non-trivial
}

TEST(SimulationState, CheckpointOfAnotherCaseIsRefused) {
  const ScratchDir dir("other");
  const CaseSpec dam = short_dam_break();
  {
    Simulation<2> sim(dam);
    CheckpointWriter w(dir / "s.ckpt", dam);
    sim.save_state(w);
    w.commit();
  }
  CaseSpec other = testing::load_case("poiseuille.json");
  CheckpointReader r(dir / "s.ckpt");
  const std::string msg = error_of([&] { r.require_case(other); });
  EXPECT_NE(msg.find("was written for case 'dam-break'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not for case 'poiseuille'"), std::string::npos) << msg;
  // The same case name with other JSON (a changed end time) is another case too.
  CaseSpec edited = dam;
  edited.source_json.replace(edited.source_json.find("0.4717"), 6, "0.5000");
  const std::string edited_msg = error_of([&] { r.require_case(edited); });
  EXPECT_NE(edited_msg.find("same case JSON"), std::string::npos) << edited_msg;
  // named once, as another version of itself
  EXPECT_NE(edited_msg.find("another version of case 'dam-break' (its JSON text differs"), std::string::npos) << edited_msg;
  EXPECT_EQ(edited_msg.find("not for case"), std::string::npos) << edited_msg;
  EXPECT_NO_THROW(r.require_case(dam));
}

TEST(CheckpointFile, MistypedArrayIsRefused) {
  const ScratchDir dir("types");
  write_sample(dir / "c.ckpt");
  CheckpointReader r(dir / "c.ckpt");
  std::vector<std::int32_t> ints;
  const std::string msg = error_of([&] { r.get_array("a.vec2", ints); });
  EXPECT_NE(msg.find("holds 2 x float64 per element, this engine expects 1 x int32"), std::string::npos) << msg;
  std::vector<Vec<2>> v;
  EXPECT_NE(error_of([&] { r.get_array("a.vec2", v, {5}); }).find("has 2 elements, expected 5"), std::string::npos);
  EXPECT_NE(error_of([&] { r.get_i64("a.double"); }).find("not an int64"), std::string::npos);
  EXPECT_NE(error_of([&] { r.get_string("a.double"); }).find("is a scalar, expected a string"), std::string::npos);
}

TEST(CheckpointFile, TruncatedFilesAreRefused) {
  const ScratchDir dir("trunc");
  write_sample(dir / "c.ckpt");
  const std::string whole = testing::slurp_file(dir / "c.ckpt");
  for (std::size_t keep : {std::size_t{0}, std::size_t{7}, std::size_t{16}, std::size_t{40}, whole.size() / 2,
                           whole.size() - 24, whole.size() - 1}) {
    std::ofstream(dir / "t.ckpt", std::ios::binary | std::ios::trunc) << whole.substr(0, keep);
    const std::string msg = error_of([&] { CheckpointReader r(dir / "t.ckpt"); });
    EXPECT_NE(msg.find("t.ckpt"), std::string::npos) << msg;
    const bool says_why = msg.find("truncated") != std::string::npos || msg.find("not a liqsph checkpoint") != std::string::npos;
    EXPECT_TRUE(says_why) << "kept " << keep << " bytes: " << msg;
  }
}

TEST(CheckpointFile, CorruptFilesAreRefused) {
  const ScratchDir dir("corrupt");
  write_sample(dir / "c.ckpt");
  std::string bytes = testing::slurp_file(dir / "c.ckpt");
  auto write = [&](const std::string& b) { std::ofstream(dir / "x.ckpt", std::ios::binary | std::ios::trunc) << b; };
  auto refusal = [&] { return error_of([&] { CheckpointReader r(dir / "x.ckpt"); }); };

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;  // one bit, inside a record
  write(flipped);
  EXPECT_NE(refusal().find("damaged (checksum mismatch)"), std::string::npos) << refusal();

  std::string magic = bytes;
  magic[0] = 'X';
  write(magic);
  EXPECT_NE(refusal().find("not a liqsph checkpoint (bad magic)"), std::string::npos);

  std::string version = bytes;
  version[8] = 99;  // the u32 version follows the 8-byte magic
  write(version);
  EXPECT_NE(refusal().find("format version 99; this build reads version 2"), std::string::npos) << refusal();

  write("this is a text file, not a checkpoint at all, but long enough to have a header");
  EXPECT_NE(refusal().find("bad magic"), std::string::npos);

  EXPECT_NE(error_of([&] { CheckpointReader r(dir / "missing.ckpt"); }).find("cannot open"), std::string::npos);
}

TEST(CheckpointFile, UncommittedWriterLeavesThePreviousCheckpoint) {
  const ScratchDir dir("atomic");
  write_sample(dir / "c.ckpt", 1.0);
  {
    CheckpointWriter w(dir / "c.ckpt", tiny_spec());
    w.put("a.double", 2.0);
    EXPECT_TRUE(fs::exists(dir / "c.ckpt.tmp"));
    // destroyed without commit(), as when an exception unwinds a checkpoint
  }
  EXPECT_FALSE(fs::exists(dir / "c.ckpt.tmp"));
  CheckpointReader r(dir / "c.ckpt");
  EXPECT_EQ(r.get_f64("a.double"), 1.0);
}

TEST(CheckpointFile, ChecksumSeesEveryByteAndItsPosition) {
  // Split updates give the same sum as one update; moved or changed bytes do not.
  std::string text = "the quick brown fox jumps over the lazy dog, 0123456789";
  Checksum64 whole, parts;
  whole.update(text.data(), text.size());
  parts.update(text.data(), 3);
  parts.update(text.data() + 3, 9);
  parts.update(text.data() + 12, text.size() - 12);
  EXPECT_EQ(whole.value(), parts.value());
  std::string swapped = text;
  std::swap(swapped[1], swapped[2]);
  EXPECT_NE(case_hash(text), case_hash(swapped));
  EXPECT_NE(case_hash(text), case_hash(text + " "));
  EXPECT_NE(case_hash(""), case_hash(std::string(1, '\0')));
}

}  // namespace
}  // namespace liqsph
