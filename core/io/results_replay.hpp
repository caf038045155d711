#pragma once
// Plays a result file (core/io/LAYOUT.md) back into a ResultSink: begin() with the probes'
// layouts, probe_samples() with every recorded row, snapshot() with every snapshot in the
// order they were written (a study quantity may compare at any of them). So an
// observer that watched a live run (a study's QuantityRecorder) gives the same answer from
// the file afterwards: the service computes a study member's quantities from its results.h5,
// however many times the run was suspended and resumed.
// Takes liqsph::io::hdf5_mutex() for the whole read (the serial HDF5 library is not
// thread-safe). finish() is not called: the file's summary is not a RunSummary.
#include <filesystem>
#include <string>

#include "core/results.hpp"

namespace liqsph::io {

// Returns "" on success, else why the file could not be read (missing, not a result file).
std::string replay_results(const std::filesystem::path& h5, ResultSink& sink);

}  // namespace liqsph::io
