#pragma once
// Reads probe samples back from a result file: a sample too large for one event is logged
// only as a reference ("in_results_file": true), and its values live in /probes/<name>
// (core/io/LAYOUT.md). Under liqsph::io::hdf5_mutex(), like the snapshot reader; works on
// `results.h5` and on a running job's `.partial` file.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace liqsphd {

// The rows of probe `name` at the given sample times, each as the values object of a probe
// event ({QUANTITY: number | [numbers]}). A time the file does not hold is left out.
std::map<double, nlohmann::json> read_probe_rows(const std::filesystem::path& h5, const std::string& name,
                                                 const std::vector<double>& times);

}  // namespace liqsphd
