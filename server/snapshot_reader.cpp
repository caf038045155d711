#include "server/snapshot_reader.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <mutex>

#include "core/io/hdf5_handles.hpp"

namespace liqsphd {

namespace io = liqsph::io;
using nlohmann::json;

namespace {

std::string read_string_attr(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return "";
  io::AttributeHandle a(H5Aopen(obj, name, H5P_DEFAULT));
  if (!a.valid()) return "";
  io::DatatypeHandle t(H5Aget_type(a.get()));
  if (H5Tget_class(t.get()) != H5T_STRING) return "";
  if (H5Tis_variable_str(t.get()) > 0) {
    io::DatatypeHandle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(t.get()));
    char* p = nullptr;
    if (H5Aread(a.get(), mem.get(), &p) < 0 || !p) return "";
    std::string s(p);
    H5free_memory(p);
    return s;
  }
  std::string s(H5Tget_size(t.get()), '\0');
  H5Aread(a.get(), t.get(), s.data());
  s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
  return s;
}

template <typename T>
bool read_scalar_attr(hid_t obj, const char* name, hid_t mem_type, T& out) {
  if (H5Aexists(obj, name) <= 0) return false;
  io::AttributeHandle a(H5Aopen(obj, name, H5P_DEFAULT));
  return a.valid() && H5Aread(a.get(), mem_type, &out) >= 0;
}

// One dataset as doubles (HDF5 converts integer datasets such as `id` and `kind`).
bool read_field(hid_t group, const std::string& name, json& out) {
  io::DatasetHandle d(H5Dopen2(group, name.c_str(), H5P_DEFAULT));
  if (!d.valid()) return false;
  io::DataspaceHandle space(H5Dget_space(d.get()));
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || rank > 2) return false;
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  std::vector<double> buf(dims[0] * (rank == 2 ? dims[1] : 1));
  if (!buf.empty() && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    return false;
  const std::size_t comps = rank == 2 ? dims[1] : 1;
  json values = json::array();
  for (std::size_t i = 0; i < dims[0]; ++i) {
    if (comps == 1) {
      values.push_back(buf[i]);
    } else {
      json row = json::array();
      for (std::size_t c = 0; c < comps; ++c) row.push_back(buf[i * comps + c]);
      values.push_back(std::move(row));
    }
  }
  out = {{"unit", read_string_attr(d.get(), "unit")}, {"components", comps}, {"values", std::move(values)}};
  return true;
}

}  // namespace

std::optional<json> read_snapshot(const std::filesystem::path& h5, std::size_t index,
                                  const std::vector<std::string>& only) {
  std::lock_guard lock(io::hdf5_mutex());
  io::silence_hdf5_errors();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(h5, ec)) return std::nullopt;
  io::FileHandle f(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) {
    io::take_hdf5_error_message();
    return std::nullopt;
  }
  char name[48];
  std::snprintf(name, sizeof name, "/snapshots/%06zu", index);
  if (H5Lexists(f.get(), "/snapshots", H5P_DEFAULT) <= 0 || H5Lexists(f.get(), name, H5P_DEFAULT) <= 0) {
    io::take_hdf5_error_message();
    return std::nullopt;
  }
  io::GroupHandle g(H5Gopen2(f.get(), name, H5P_DEFAULT));
  if (!g.valid()) return std::nullopt;
  double time = 0;
  long long step = 0;
  read_scalar_attr(g.get(), "time", H5T_NATIVE_DOUBLE, time);
  read_scalar_attr(g.get(), "step", H5T_NATIVE_LLONG, step);
  H5G_info_t info{};
  H5Gget_info(g.get(), &info);
  json fields = json::object();
  std::size_t count = 0;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char link[256];
    if (H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, link, sizeof link, H5P_DEFAULT) < 0)
      continue;
    const std::string field = link;
    if (!only.empty() && field != "position" && std::find(only.begin(), only.end(), field) == only.end()) continue;
    json j;
    if (read_field(g.get(), field, j)) {
      count = j["values"].size();
      fields[field] = std::move(j);
    }
  }
  io::take_hdf5_error_message();
  return json{{"index", index}, {"time", time}, {"step", step}, {"count", count}, {"fields", std::move(fields)}};
}

}  // namespace liqsphd
