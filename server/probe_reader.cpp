#include "server/probe_reader.hpp"

#include <hdf5.h>

#include <cmath>
#include <mutex>

#include "core/io/hdf5_handles.hpp"

namespace liqsphd {

namespace io = liqsph::io;
using nlohmann::json;

namespace {

// As the events write numbers: a non-finite value is null.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Row `row` of a (T) or (T x width) dataset.
bool read_row(hid_t group, const std::string& name, hsize_t row, json& out) {
  io::DatasetHandle d(H5Dopen2(group, name.c_str(), H5P_DEFAULT));
  if (!d.valid()) return false;
  io::DataspaceHandle space(H5Dget_space(d.get()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || rank > 2) return false;
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (row >= dims[0]) return false;
  const hsize_t start[2] = {row, 0}, count[2] = {1, rank == 2 ? dims[1] : 1};
  if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0) return false;
  io::DataspaceHandle mem(H5Screate_simple(1, &count[1], nullptr));
  std::vector<double> buf(count[1]);
  if (H5Dread(d.get(), H5T_NATIVE_DOUBLE, mem.get(), space.get(), H5P_DEFAULT, buf.data()) < 0) return false;
  if (rank == 1) {
    out = num(buf[0]);
  } else {
    out = json::array();
    for (double v : buf) out.push_back(num(v));
  }
  return true;
}

}  // namespace

std::map<double, json> read_probe_rows(const std::filesystem::path& h5, const std::string& name,
                                       const std::vector<double>& times) {
  std::map<double, json> out;
  if (times.empty()) return out;
  std::lock_guard lock(io::hdf5_mutex());
  io::silence_hdf5_errors();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(h5, ec)) return out;
  io::FileHandle f(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const std::string path = "/probes/" + name;
  if (!f.valid() || H5Lexists(f.get(), "/probes", H5P_DEFAULT) <= 0 ||
      H5Lexists(f.get(), path.c_str(), H5P_DEFAULT) <= 0) {
    io::take_hdf5_error_message();
    return out;
  }
  io::GroupHandle g(H5Gopen2(f.get(), path.c_str(), H5P_DEFAULT));
  if (!g.valid()) return out;
  std::vector<double> time;
  {
    io::DatasetHandle d(H5Dopen2(g.get(), "time", H5P_DEFAULT));
    if (!d.valid()) return out;
    io::DataspaceHandle space(H5Dget_space(d.get()));
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space.get(), &n, nullptr);
    time.resize(n);
    if (n && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, time.data()) < 0) return out;
  }
  std::vector<std::string> quantities;
  H5G_info_t info{};
  H5Gget_info(g.get(), &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char link[256];
    if (H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, link, sizeof link, H5P_DEFAULT) < 0) continue;
    const std::string q = link;
    if (q != "time" && q != "coordinates") quantities.push_back(q);
  }
  std::map<double, hsize_t> row_of;
  for (hsize_t i = 0; i < time.size(); ++i) row_of.emplace(time[i], i);
  for (double t : times) {
    // The event holds the sample's time exactly as the file does (JSON round-trips doubles).
    const auto it = row_of.find(t);
    if (it == row_of.end()) continue;
    const hsize_t row = it->second;
    json values = json::object();
    for (const auto& q : quantities) {
      json v;
      if (read_row(g.get(), q, row, v)) values[q] = std::move(v);
    }
    out[t] = std::move(values);
  }
  io::take_hdf5_error_message();
  return out;
}

}  // namespace liqsphd
