#pragma once
// Every dataset and attribute of an HDF5 file as path -> bytes, read with the plain HDF5 C
// API, so that two result files can be compared value for value (bitwise for numbers).
#include <hdf5.h>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace liqsph::testing {

namespace h5dump_detail {

// Numbers: their bytes in native order. Variable-length strings: the texts joined by NUL.
inline std::string read_values(hid_t obj, bool attribute) {
  const hid_t type = attribute ? H5Aget_type(obj) : H5Dget_type(obj);
  const hid_t space = attribute ? H5Aget_space(obj) : H5Dget_space(obj);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::string out;
  if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0) {
    std::vector<char*> texts(static_cast<std::size_t>(n), nullptr);
    const herr_t rc = attribute ? H5Aread(obj, type, texts.data())
                                : H5Dread(obj, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, texts.data());
    if (rc < 0) throw std::runtime_error("cannot read strings");
    for (char* t : texts) {
      out += t ? t : "";
      out += '\0';
    }
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, texts.data());
  } else {
    const hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
    out.resize(static_cast<std::size_t>(n) * H5Tget_size(native));
    const herr_t rc = attribute ? H5Aread(obj, native, out.data())
                                : H5Dread(obj, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
    H5Tclose(native);
    if (rc < 0) throw std::runtime_error("cannot read values");
  }
  int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[8] = {};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  std::string shape = "(";
  for (int d = 0; d < rank; ++d) shape += std::to_string(dims[d]) + (d + 1 < rank ? "," : "");
  H5Sclose(space);
  H5Tclose(type);
  return shape + ")" + out;
}

struct Visit {
  std::map<std::string, std::string>* out;
};

inline herr_t attr_cb(hid_t obj, const char* name, const H5A_info_t*, void* data) {
  auto* v = static_cast<std::pair<std::map<std::string, std::string>*, std::string>*>(data);
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  (*v->first)[v->second + "@" + name] = read_values(a, true);
  H5Aclose(a);
  return 0;
}

inline herr_t object_cb(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto* out = static_cast<std::map<std::string, std::string>*>(data);
  const std::string path = std::string("/") + (std::string(name) == "." ? "" : name);
  const hid_t obj = H5Oopen(root, name, H5P_DEFAULT);
  std::pair<std::map<std::string, std::string>*, std::string> ctx{out, path};
  hsize_t idx = 0;
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, attr_cb, &ctx);
  if (info->type == H5O_TYPE_DATASET) (*out)[path] = read_values(obj, false);
  if (info->type == H5O_TYPE_GROUP) (*out)[path + "/"] = "group";
  H5Oclose(obj);
  return 0;
}

}  // namespace h5dump_detail

inline std::map<std::string, std::string> dump_h5(const std::filesystem::path& file) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file.string());
  std::map<std::string, std::string> out;
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, h5dump_detail::object_cb, &out);
  H5Fclose(f);
  return out;
}

}  // namespace liqsph::testing
