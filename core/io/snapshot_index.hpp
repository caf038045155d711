#pragma once
// The writer's index of the snapshots written so far (what the XDMF sidecar is rendered
// from), as bytes for a checkpoint. The HDF5 file holds the same facts, but not the fields'
// write order, which the sidecar keeps; so a resumed run's XDMF equals an uninterrupted one's.
#include <string>
#include <vector>

#include "core/io/xdmf_writer.hpp"

namespace liqsph::io {

std::vector<unsigned char> encode_snapshots(const std::vector<XdmfSnapshot>& snapshots);
// Throws IoError(file, "resume", ...) for bytes that do not decode completely.
std::vector<XdmfSnapshot> decode_snapshots(const std::vector<unsigned char>& bytes, const std::string& file);

}  // namespace liqsph::io
