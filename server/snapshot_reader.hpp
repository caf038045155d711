#pragma once
// Reads one snapshot of a result file back as JSON (GET /jobs/{id}/results/snapshots/{k}),
// straight from the HDF5 file the worker writes, under liqsph::io::hdf5_mutex() because
// the serial HDF5 library is not thread-safe. Works on a finished `results.h5` and on the
// `.partial` file of a running job (the writer flushes after every snapshot).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace liqsphd {

// {index, time, step, count, fields: {NAME: {unit, components, values}}}: values is a flat
// array for a scalar field, else one array of `components` numbers per particle.
// nullopt when the file or that snapshot does not exist. `only` (if not empty) limits the
// fields; "position" is always included.
std::optional<nlohmann::json> read_snapshot(const std::filesystem::path& h5, std::size_t index,
                                            const std::vector<std::string>& only);

}  // namespace liqsphd
