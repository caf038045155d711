#pragma once
// The XDMF sidecar: a light XML index over the HDF5 snapshots so ParaView (Xdmf3 reader)
// opens the particles as a time series of Polyvertex grids.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace liqsph::io {

// What the sidecar needs to know about one snapshot group of the result file.
struct XdmfSnapshot {
  struct Field {
    std::string name;
    int components = 1;
  };
  std::string group;  // "/snapshots/000000"
  double time = 0.0;  // s
  long step = 0;
  std::size_t count = 0;      // particles
  std::vector<Field> fields;  // includes "position" (N x 3), which becomes the Geometry
};

// The XDMF document for `snapshots` stored in `h5_name` (a name relative to the XDMF
// file), whose shared `/connectivity` dataset holds `connectivity_size` indices.
// Snapshots without particles are left out (ParaView rejects empty topologies).
std::string render_xdmf(const std::string& h5_name, const std::vector<XdmfSnapshot>& snapshots,
                        std::size_t connectivity_size);

// Writes render_xdmf(...) to `path` (through a temporary file, then renamed);
// throws IoError on failure.
void write_xdmf(const std::filesystem::path& path, const std::string& h5_name,
                const std::vector<XdmfSnapshot>& snapshots, std::size_t connectivity_size);

}  // namespace liqsph::io
