#pragma once
// Reads one snapshot of a result file back as JSON (GET /jobs/{id}/results/snapshots/{k}),
// straight from the HDF5 file the worker writes, under liqsph::io::hdf5_mutex() because
// the serial HDF5 library is not thread-safe. Works on a finished `results.h5` and on the
// `.partial` file of a running job (the writer flushes after every snapshot).
//
// The reply is written as JSON text from the raw arrays, one field at a time (see
// json_text.hpp), and its size is known from the datasets' shapes before any value is
// read, so a snapshot too large for one reply is refused without reading it.
#include <filesystem>
#include <string>
#include <vector>

namespace liqsphd {

struct SnapshotText {
  enum class Status { Ok, Missing, TooLarge, NotHeld };
  Status status = Status::Missing;
  double values = 0;     // numbers the reply holds (Ok), or would hold (TooLarge)
  std::string json;      // the document (Ok)
  std::vector<std::string> not_held, held;  // NotHeld: the fields asked for that it lacks, and its own
};

// The document: {count, fields: {NAME: {components, unit, values}}, index, jobID, partial,
// step, time} (keys in nlohmann's order): values is a flat array for a scalar field, else
// one array of `components` numbers per particle. Missing when the file or that snapshot
// does not exist; TooLarge (nothing read) when it would hold more than `max_values`
// numbers. `only` (if not empty) limits the fields; "position" is always included. NotHeld
// (nothing read) when `only` names a field the snapshot does not hold: a misspelt name, or
// one the case did not record.
SnapshotText read_snapshot(const std::filesystem::path& h5, std::size_t index, const std::vector<std::string>& only,
                           const std::string& job_id, bool partial, double max_values);

}  // namespace liqsphd
