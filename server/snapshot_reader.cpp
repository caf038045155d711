#include "server/snapshot_reader.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <mutex>

#include "core/io/hdf5_handles.hpp"
#include "core/io/hdf5_primitives.hpp"
#include "server/json_text.hpp"

namespace liqsphd {

namespace io = liqsph::io;

namespace {

template <typename T>
bool read_scalar_attr(hid_t obj, const char* name, hid_t mem_type, T& out) {
  if (H5Aexists(obj, name) <= 0) return false;
  io::AttributeHandle a(H5Aopen(obj, name, H5P_DEFAULT));
  return a.valid() && H5Aread(a.get(), mem_type, &out) >= 0;
}

struct Field {
  std::string name;
  std::size_t rows = 0, comps = 1;
};

// A field's shape, without reading it: (N) or (N x comps).
bool field_shape(hid_t group, Field& f) {
  io::DatasetHandle d(H5Dopen2(group, f.name.c_str(), H5P_DEFAULT));
  if (!d.valid()) return false;
  io::DataspaceHandle space(H5Dget_space(d.get()));
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || rank > 2) return false;
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  f.rows = dims[0];
  f.comps = rank == 2 ? dims[1] : 1;
  return true;
}

// One field's member, `"NAME":{"components":C,"unit":"U","values":[...]}`, appended to
// `out` from its dataset read as doubles (HDF5 converts integer ones such as `id`).
bool append_field(hid_t group, const Field& f, std::string& out) {
  io::DatasetHandle d(H5Dopen2(group, f.name.c_str(), H5P_DEFAULT));
  if (!d.valid()) return false;
  std::vector<double> buf(f.rows * f.comps);
  if (!buf.empty() && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    return false;
  json_text::string(out, f.name);
  out += ":{\"components\":";
  json_text::integer(out, static_cast<long long>(f.comps));
  out += ",\"unit\":";
  json_text::string(out, io::h5::read_attr_string(d.get(), "unit"));
  out += ",\"values\":[";
  for (std::size_t i = 0; i < f.rows; ++i) {
    if (i) out += ',';
    if (f.comps == 1) {
      json_text::number(out, buf[i]);
      continue;
    }
    out += '[';
    for (std::size_t c = 0; c < f.comps; ++c) {
      if (c) out += ',';
      json_text::number(out, buf[i * f.comps + c]);
    }
    out += ']';
  }
  out += "]}";
  return true;
}

}  // namespace

SnapshotText read_snapshot(const std::filesystem::path& h5, std::size_t index, const std::vector<std::string>& only,
                           const std::string& job_id, bool partial, double max_values) {
  SnapshotText result;
  std::lock_guard lock(io::hdf5_mutex());
  io::silence_hdf5_errors();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(h5, ec)) return result;
  io::FileHandle f(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) {
    io::take_hdf5_error_message();
    return result;
  }
  char name[48];
  std::snprintf(name, sizeof name, "/snapshots/%06zu", index);
  if (H5Lexists(f.get(), "/snapshots", H5P_DEFAULT) <= 0 || H5Lexists(f.get(), name, H5P_DEFAULT) <= 0) {
    io::take_hdf5_error_message();
    return result;
  }
  io::GroupHandle g(H5Gopen2(f.get(), name, H5P_DEFAULT));
  if (!g.valid()) return result;
  double time = 0;
  long long step = 0;
  read_scalar_attr(g.get(), "time", H5T_NATIVE_DOUBLE, time);
  read_scalar_attr(g.get(), "step", H5T_NATIVE_LLONG, step);
  H5G_info_t info{};
  H5Gget_info(g.get(), &info);
  // Links come in name order, the order nlohmann gave the members before.
  std::vector<Field> fields;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char link[256];
    if (H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, link, sizeof link, H5P_DEFAULT) < 0)
      continue;
    Field fd{link};
    result.held.push_back(fd.name);
    if (!only.empty() && fd.name != "position" && std::find(only.begin(), only.end(), fd.name) == only.end()) continue;
    if (!field_shape(g.get(), fd)) continue;
    result.values += static_cast<double>(fd.rows) * static_cast<double>(fd.comps);
    fields.push_back(std::move(fd));
  }
  for (const auto& name : only)
    if (std::find(result.held.begin(), result.held.end(), name) == result.held.end()) result.not_held.push_back(name);
  if (!result.not_held.empty()) {
    io::take_hdf5_error_message();
    result.status = SnapshotText::Status::NotHeld;
    return result;
  }
  if (result.values > max_values) {
    io::take_hdf5_error_message();
    result.status = SnapshotText::Status::TooLarge;
    return result;
  }
  std::string& out = result.json;
  // ~20 characters a number: one allocation for most snapshots rather than a doubling series.
  out.reserve(static_cast<std::size_t>(result.values) * 20 + 256);
  out += "{\"count\":";
  json_text::integer(out, static_cast<long long>(fields.empty() ? 0 : fields.back().rows));
  out += ",\"fields\":{";
  bool first = true;
  for (const auto& fd : fields) {
    const std::size_t before = out.size();
    if (!first) out += ',';
    if (!append_field(g.get(), fd, out)) {
      out.resize(before);
      continue;
    }
    first = false;
  }
  out += "},\"index\":";
  json_text::integer(out, static_cast<long long>(index));
  out += ",\"jobID\":";
  json_text::string(out, job_id);
  out += partial ? ",\"partial\":true" : ",\"partial\":false";
  out += ",\"step\":";
  json_text::integer(out, step);
  out += ",\"time\":";
  json_text::number(out, time);
  out += '}';
  io::take_hdf5_error_message();
  result.status = SnapshotText::Status::Ok;
  return result;
}

}  // namespace liqsphd
