#include "api/snapshot_formats.hpp"

#include <cstdio>
#include <stdexcept>
#include <vector>

namespace liqsph::api {

using nlohmann::json;

namespace {

// A field's values as one flat array of count x components numbers (a scalar field is
// stored flat, a vector one array per particle).
struct Flat {
  std::string name, unit;
  int components = 1;
  std::vector<double> values;
};

std::vector<Flat> flatten(const json& snap, std::size_t& count) {
  if (!snap.contains("fields") || !snap["fields"].contains("position"))
    throw std::invalid_argument("the snapshot has no position field");
  count = snap.value("count", std::size_t{0});
  std::vector<Flat> out;
  auto add = [&](const std::string& name, const json& f) {
    Flat x{name, f.value("unit", std::string()), f.value("components", 1), {}};
    x.values.reserve(count * static_cast<std::size_t>(x.components));
    for (const json& v : f["values"]) {
      if (v.is_array())
        for (const json& c : v) x.values.push_back(c.is_number() ? c.get<double>() : 0.0);
      else
        x.values.push_back(v.is_number() ? v.get<double>() : 0.0);
    }
    if (x.values.size() != count * static_cast<std::size_t>(x.components))
      throw std::invalid_argument("field '" + name + "' holds " + std::to_string(x.values.size()) + " numbers, not " +
                                  std::to_string(count) + " x " + std::to_string(x.components));
    out.push_back(std::move(x));
  };
  add("position", snap["fields"]["position"]);  // first: the points
  for (const auto& [name, f] : snap["fields"].items())
    if (name != "position") add(name, f);
  return out;
}

void number(std::string& out, double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  out += b;
}

}  // namespace

std::string snapshot_csv(const json& snap) {
  std::size_t n = 0;
  const auto fields = flatten(snap, n);
  static const char* axes[] = {"_x", "_y", "_z"};
  std::string out;  // the position's columns: x, y in 2D, x, y, z in 3D
  for (int c = 0; c < fields[0].components && c < 3; ++c) out += std::string(c ? "," : "") + ("xyz"[c]);
  for (std::size_t f = 1; f < fields.size(); ++f)
    for (int c = 0; c < fields[f].components; ++c)
      out += "," + fields[f].name + (fields[f].components > 1 && c < 3 ? axes[c] : "");
  out += "\n";
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t f = 0; f < fields.size(); ++f)
      for (int c = 0; c < fields[f].components; ++c) {
        if (f || c) out += ",";
        number(out, fields[f].values[i * static_cast<std::size_t>(fields[f].components) + static_cast<std::size_t>(c)]);
      }
    out += "\n";
  }
  return out;
}

std::string snapshot_vtu(const json& snap) {
  std::size_t n = 0;
  const auto fields = flatten(snap, n);
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "<UnstructuredGrid>\n<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">";
  number(out, snap.value("time", 0.0));
  out += "</DataArray></FieldData>\n<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" + std::to_string(n) +
         "\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  const Flat& pos = fields[0];
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      if (c) out += " ";
      number(out, c < pos.components ? pos.values[i * static_cast<std::size_t>(pos.components) + static_cast<std::size_t>(c)] : 0.0);
    }
    out += "\n";
  }
  out += "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += std::to_string(i) + (i + 1 < n ? " " : "\n");
  out += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += std::to_string(i + 1) + (i + 1 < n ? " " : "\n");
  out += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";  // 1: VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) out += i + 1 < n ? "1 " : "1\n";
  out += "</DataArray>\n</Cells>\n<PointData>\n";
  for (std::size_t f = 1; f < fields.size(); ++f) {
    out += "<DataArray type=\"Float64\" Name=\"" + fields[f].name + "\" NumberOfComponents=\"" +
           std::to_string(fields[f].components) + "\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < fields[f].values.size(); ++k) {
      number(out, fields[f].values[k]);
      out += (k + 1) % static_cast<std::size_t>(fields[f].components) == 0 ? "\n" : " ";
    }
    out += "</DataArray>\n";
  }
  out += "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

}  // namespace liqsph::api
