#include "core/io/hdf5_writer.hpp"

#include <type_traits>

#include "core/run_summary_fields.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <system_error>

#include "core/io/hdf5_primitives.hpp"
#include "core/io/io_error.hpp"
#include "core/fields.hpp"
#include "core/io/snapshot_index.hpp"
#include "core/sim/checkpoint.hpp"

namespace liqsph::io {

namespace {

constexpr int kFormatVersion = 2;  // 2: vectors D wide, ids and kinds int64, the time index, modules listed once

std::string snapshot_name(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", index);
  return buf;
}

}  // namespace

Hdf5ResultWriter::Hdf5ResultWriter(std::filesystem::path directory, std::string base_name, XdmfReference reference)
    : directory_(std::move(directory)), base_(std::move(base_name)), reference_(reference) {
  file_ = partial_path().string();
}

Hdf5ResultWriter::~Hdf5ResultWriter() {
  std::lock_guard lock(hdf5_mutex());
  if (!h5_.valid()) return;
  try {
    flush_probes();
  } catch (...) {
    // Keep whatever is already in the file; the run is being abandoned anyway.
  }
  try {
    close_file();
  } catch (...) {
  }
}

std::filesystem::path Hdf5ResultWriter::partial_path() const {
  return directory_ / (base_ + ".h5.partial");
}
std::filesystem::path Hdf5ResultWriter::h5_path() const { return directory_ / (base_ + ".h5"); }
std::filesystem::path Hdf5ResultWriter::xdmf_path() const {
  return directory_ / (base_ + ".xdmf");
}

void Hdf5ResultWriter::require_open(const char* call) const {
  if (!begun_) throw IoError(file_, call, "begin() has not been called");
  if (finished_) throw IoError(file_, call, "the run has already been finished");
  if (!h5_.valid()) throw IoError(file_, call, "the file was closed after an earlier error");
}

void Hdf5ResultWriter::begin(const RunHeader& header) {
  std::lock_guard lock(hdf5_mutex());
  silence_hdf5_errors();
  if (begun_) throw IoError(file_, "begin", "begin() was already called");
  require_link_name(file_, "begin", "base", base_);

  prepare_directory();

  h5_ = FileHandle(check(H5Fcreate(file_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                         file_, "H5Fcreate", "creating the result file"));
  begun_ = true;
  try {
    write_header(header);
    check(H5Fflush(h5_.get(), H5F_SCOPE_GLOBAL), file_, "H5Fflush", "after the header");
  } catch (...) {
    // Leave a closed `.partial` behind; later calls report the earlier failure.
    try {
      close_file();
    } catch (...) {
    }
    throw;
  }
}

void Hdf5ResultWriter::prepare_directory() {
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) throw IoError(directory_.string(), "create_directories", ec.message());
  for (const auto& stale : {h5_path(), xdmf_path()}) {
    std::filesystem::remove(stale, ec);
    if (ec) throw IoError(stale.string(), "remove", ec.message());
  }
}

void Hdf5ResultWriter::checkpoint(CheckpointWriter& out) {
  std::lock_guard lock(hdf5_mutex());
  require_open("checkpoint");
  // Everything into the file, then the file to disk: H5Fflush writes the raw data and the
  // metadata cache, so the bytes on disk are a complete file that H5Fopen accepts.
  flush_probes();
  check(H5Fflush(h5_.get(), H5F_SCOPE_GLOBAL), file_, "H5Fflush", "for a checkpoint");
  out.put("sink.hdf5.base", base_);
  out.put_file("sink.hdf5.partial", partial_path());
  const auto index = encode_snapshots(snapshots_);
  out.put_bytes("sink.hdf5.snapshots", index.data(), index.size());
}

void Hdf5ResultWriter::resume(const RunHeader& header, const CheckpointReader& in) {
  std::lock_guard lock(hdf5_mutex());
  silence_hdf5_errors();
  if (begun_) throw IoError(file_, "resume", "begin() or resume() was already called");
  require_link_name(file_, "resume", "base", base_);
  if (!in.has("sink.hdf5.partial"))
    throw IoError(file_, "resume", "checkpoint '" + in.path().string() +
                                       "' holds no result file (it was written through another sink)");
  std::vector<XdmfSnapshot> snapshots = decode_snapshots(in.get_bytes("sink.hdf5.snapshots"), file_);
  prepare_directory();
  in.extract_file("sink.hdf5.partial", partial_path());

  h5_ = FileHandle(check(H5Fopen(file_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), file_, "H5Fopen",
                         "reopening the result file restored from the checkpoint"));
  begun_ = true;
  try {
    const hid_t root = h5_.get();
    GroupHandle probes = h5::open_group(file_, root, "probes");
    probes_.reserve(header.probes.size());
    for (const ProbeLayout& layout : header.probes)
      probes_.emplace_back(ProbeRecorder::Reopen{}, file_, probes.get(), layout, kProbeFlushEvery);
    snapshots_group_ = h5::open_group(file_, root, "snapshots");
    snapshot_times_ = h5::open_dataset(file_, root, "snapshot_times");
    snapshot_steps_ = h5::open_dataset(file_, root, "snapshot_steps");
    header_ = header;
    if (h5::link_count(file_, snapshots_group_.get()) != snapshots.size())
      throw IoError(file_, "resume", "the restored file and the checkpoint's index disagree on the snapshots");
    snapshots_ = std::move(snapshots);
    if (h5::link_exists(file_, root, "connectivity")) {
      connectivity_ = h5::open_dataset(file_, root, "connectivity");
      connectivity_size_ = h5::dataset_shape(file_, connectivity_.get()).rows;
    }
  } catch (...) {
    try {
      close_file();
    } catch (...) {
    }
    throw;
  }
}

void Hdf5ResultWriter::write_header(const RunHeader& header) {
  const hid_t root = h5_.get();
  h5::write_attr_string(file_, root, "format", "liqsph-results");
  h5::write_attr_int(file_, root, "format_version", kFormatVersion);
  h5::write_attr_string(file_, root, "case_name", header.case_name);
  h5::write_attr_int(file_, root, "dimension", header.dimension);
  h5::write_attr_int(file_, root, "fluid_particles",
                     static_cast<std::int64_t>(header.fluid_particles));
  h5::write_attr_int(file_, root, "wall_particles",
                     static_cast<std::int64_t>(header.wall_particles));
  h5::write_attr_double(file_, root, "spacing", header.spacing);
  h5::write_attr_string(file_, root, "spacing_unit", "m");
  h5::write_attr_double(file_, root, "smoothing_length", header.smoothing_length);
  h5::write_attr_string(file_, root, "smoothing_length_unit", "m");

  h5::write_string(file_, root, "case", header.case_json);
  {
    GroupHandle modules = h5::create_group(file_, root, "modules");
    h5::write_strings(file_, modules.get(), "names", header.modules);
  }

  GroupHandle probes = h5::create_group(file_, root, "probes");
  probes_.reserve(header.probes.size());
  for (const ProbeLayout& layout : header.probes) {
    probes_.emplace_back(file_, probes.get(), layout, kProbeFlushEvery, header.dimension);
  }
  snapshots_group_ = h5::create_group(file_, root, "snapshots");
  // the time index: row k is /snapshots/%06d k's time and step, grown with every snapshot
  snapshot_times_ = h5::create_extendable(file_, root, "snapshot_times", H5T_IEEE_F64LE, 0, 64);
  h5::write_attr_string(file_, snapshot_times_.get(), "unit", "s");
  snapshot_steps_ = h5::create_extendable(file_, root, "snapshot_steps", H5T_STD_I64LE, 0, 64);
  header_ = header;
}

void Hdf5ResultWriter::snapshot(const SnapshotView& snap) {
  std::lock_guard lock(hdf5_mutex());
  require_open("snapshot");

  const auto position = std::find_if(snap.fields.begin(), snap.fields.end(),
                                     [](const FieldView& f) { return f.name == "position"; });
  if (position == snap.fields.end() || position->components != header_.dimension) {
    throw IoError(file_, "snapshot", "a snapshot needs a 'position' field of " + std::to_string(header_.dimension) +
                                         " components (the run's dimension)");
  }
  const std::size_t count = position->count;
  for (const FieldView& f : snap.fields) {
    require_link_name(file_, "snapshot", "field", f.name);
    if (f.components < 1 || f.count != count || (f.count > 0 && f.data == nullptr)) {
      throw IoError(file_, "snapshot",
                    "field '" + f.name + "' must hold " + std::to_string(count) +
                        " rows of >= 1 components with data");
    }
  }

  XdmfSnapshot record;
  record.group = "/snapshots/" + snapshot_name(snapshots_.size());
  record.time = snap.time;
  record.step = snap.step;
  record.count = count;

  GroupHandle group =
      h5::create_group(file_, snapshots_group_.get(), snapshot_name(snapshots_.size()));
  h5::write_attr_double(file_, group.get(), "time", snap.time);
  h5::write_attr_string(file_, group.get(), "time_unit", "s");
  h5::write_attr_int(file_, group.get(), "step", snap.step);
  std::vector<std::int64_t> whole;
  for (const FieldView& f : snap.fields) {
    const hsize_t cols = f.components == 1 ? 0 : static_cast<hsize_t>(f.components);
    DatasetHandle dset;
    if (const FieldInfo* info = find_field(f.name); info && info->integer && f.components == 1) {
      // ids and kinds as the whole numbers they are (they travel as doubles, exact below 2^53)
      whole.assign(f.data, f.data + f.count);
      dset = h5::write_int64s(file_, group.get(), f.name, whole);
    } else {
      dset = h5::write_doubles(file_, group.get(), f.name, f.data, {f.count, cols});
    }
    h5::write_attr_string(file_, dset.get(), "unit", f.unit);
    record.fields.push_back({f.name, f.components});
  }
  group.reset();
  const std::int64_t step = snap.step;
  h5::append_rows(file_, snapshot_times_.get(), H5T_NATIVE_DOUBLE, &snap.time, 1, 0);
  h5::append_rows(file_, snapshot_steps_.get(), H5T_NATIVE_INT64, &step, 1, 0);

  ensure_connectivity(count);
  flush_probes();
  check(H5Fflush(h5_.get(), H5F_SCOPE_GLOBAL), file_, "H5Fflush", record.group);
  snapshots_.push_back(std::move(record));
}

void Hdf5ResultWriter::ensure_connectivity(std::size_t count) {
  if (!connectivity_.valid()) {
    const hsize_t chunk = std::clamp<std::size_t>(count, 1, 65536);
    connectivity_ = h5::create_extendable(file_, h5_.get(), "connectivity", H5T_STD_I32LE, 0,
                                          chunk);
  }
  if (count <= connectivity_size_) return;
  if (count > static_cast<std::size_t>(INT32_MAX)) {
    throw IoError(file_, "snapshot", "more particles than 32-bit connectivity can index");
  }
  std::vector<std::int32_t> indices(count - connectivity_size_);
  std::iota(indices.begin(), indices.end(), static_cast<std::int32_t>(connectivity_size_));
  h5::append_rows(file_, connectivity_.get(), H5T_NATIVE_INT32, indices.data(), indices.size(),
                  0);
  connectivity_size_ = count;
}

void Hdf5ResultWriter::probe_samples(const std::vector<ProbeSample>& samples) {
  std::lock_guard lock(hdf5_mutex());
  require_open("probe_samples");
  for (const ProbeSample& sample : samples) {
    if (sample.probe >= probes_.size()) {
      throw IoError(file_, "probe_samples",
                    "sample for probe index " + std::to_string(sample.probe) + " but only " +
                        std::to_string(probes_.size()) + " probes were declared");
    }
    probes_[sample.probe].add(sample);
  }
}

void Hdf5ResultWriter::flush_probes() {
  for (ProbeRecorder& probe : probes_) probe.flush();
}

void Hdf5ResultWriter::finish(const RunSummary& summary) {
  std::lock_guard lock(hdf5_mutex());
  require_open("finish");
  flush_probes();
  {
    GroupHandle run = h5::create_group(file_, h5_.get(), "run");
    const hid_t g = run.get();
    // every scalar field as an attribute, with "<name>_unit" beside those that have one
    // (core/run_summary_fields.hpp)
    auto attr = [&](hid_t where) {
      return [this, where](const char* name, const auto& value, const char* unit) {
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, std::string>) h5::write_attr_string(file_, where, name, value);
        else if constexpr (std::is_same_v<T, bool>) h5::write_attr_int(file_, where, name, value ? 1 : 0);
        else if constexpr (std::is_integral_v<T>) h5::write_attr_int(file_, where, name, static_cast<std::int64_t>(value));
        else h5::write_attr_double(file_, where, name, value);
        if (*unit) h5::write_attr_string(file_, where, std::string(name) + "_unit", unit);
      };
    };
    for_each_summary_field(summary, attr(g));
    {  // what the viscosity (a rheology's mu_eff) did to the run: core/results.hpp
      GroupHandle visc = h5::create_group(file_, g, "viscosity");
      for_each_viscosity_field(summary.viscosity, attr(visc.get()));
      h5::write_attr_string(file_, visc.get(), "unit", "Pa s");  // the group's unit, as files before 2026-12-24
    }

    if (summary.lateral_spread) write_lateral_spread(g, *summary.lateral_spread);

    // one row per module of /modules/names, in its order: the list itself is not repeated
    std::vector<double> seconds;
    std::vector<std::int64_t> calls;
    for (const std::string& name : header_.modules) {
      const auto m = std::find_if(summary.modules.begin(), summary.modules.end(),
                                  [&](const ModuleTiming& t) { return t.name == name; });
      seconds.push_back(m == summary.modules.end() ? 0.0 : m->seconds);
      calls.push_back(m == summary.modules.end() ? 0 : m->calls);
    }
    GroupHandle modules = h5::create_group(file_, g, "modules");
    DatasetHandle secs =
        h5::write_doubles(file_, modules.get(), "seconds", seconds.data(), {seconds.size(), 0});
    h5::write_attr_string(file_, secs.get(), "unit", "s");
    h5::write_int64s(file_, modules.get(), "calls", calls);
  }
  close_file();

  std::error_code ec;
  std::filesystem::rename(partial_path(), h5_path(), ec);
  if (ec) throw IoError(file_, "rename", "to '" + h5_path().string() + "': " + ec.message());
  finished_ = true;
  write_xdmf(xdmf_path(), xdmf_h5_reference(h5_path(), reference_), snapshots_, connectivity_size_);
}

// /run/lateral_spread (core/io/LAYOUT.md): the site's empirical estimates beside the SPH value.
void Hdf5ResultWriter::write_lateral_spread(hid_t run, const LateralSpreadReport& r) {
  GroupHandle group = h5::create_group(file_, run, "lateral_spread");
  const hid_t lg = group.get();
  if (r.has_sph) {
    h5::write_attr_string(file_, lg, "sph_probe", r.probe);
    h5::write_attr_double(file_, lg, "sph_displacement", r.sph_displacement);
    h5::write_attr_string(file_, lg, "sph_displacement_unit", "m");
  }
  for (const auto& e : r.estimates) {
    GroupHandle method = h5::create_group(file_, lg, e.method);
    const hid_t mg = method.get();
    h5::write_attr_string(file_, mg, "reference", e.reference);
    h5::write_attr_int(file_, mg, "computed", e.computed ? 1 : 0);
    if (e.computed) {
      h5::write_attr_double(file_, mg, "displacement", e.displacement);
      h5::write_attr_string(file_, mg, "displacement_unit", "m");
      h5::write_attr_double(file_, mg, "low", e.low);
      h5::write_attr_double(file_, mg, "high", e.high);
      h5::write_attr_string(file_, mg, "range", e.range);
      std::string warnings;
      for (const auto& w : e.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
      h5::write_attr_string(file_, mg, "warnings", warnings);
    } else {
      h5::write_attr_string(file_, mg, "missing", e.missing);
    }
  }
}

void Hdf5ResultWriter::close_file() {
  probes_.clear();
  connectivity_.reset();
  snapshot_times_.reset();
  snapshot_steps_.reset();
  snapshots_group_.reset();
  check(h5_.reset(), file_, "H5Fclose", "closing the result file");
}

}  // namespace liqsph::io
