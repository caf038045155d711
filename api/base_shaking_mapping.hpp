#pragma once
// physics.base_shaking -> BaseShakingSpec (internal to liqsph_api), and the acceleration
// record's reader: rows of (time, a_x[, a_y[, a_z]]) given as CSV text or as a JSON array.
//
// A record is checked as any input: at least two rows, the same width on every row (2 to
// D + 1 numbers), every value finite, times >= 0 and strictly increasing, and |a| within
// 1000 m/s^2 after unit conversion. Each problem names its pointer and, for CSV text, its
// line. The units are part of the record (`units`: time in s or ms, acceleration in m/s2,
// cm/s2 (gal) or g), never guessed.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/validation_error.hpp"
#include "core/physics/base_shaking.hpp"

namespace liqsph::api::detail {

// Throws ValidationError with every problem of the block at `pointer`.
BaseShakingSpec map_base_shaking(const nlohmann::json& block, int dimension, const std::string& pointer);

// CSV text -> rows of numbers. Blank lines and lines starting with '#' are skipped; the first
// other line may be a header (it is skipped when its first field is not a number). Fields
// are separated by commas, semicolons, tabs or spaces. Problems go to `out`, at `pointer`,
// with the line number; `lines` gets the line number of each row.
std::vector<std::vector<double>> read_csv_rows(const std::string& text, const std::string& pointer,
                                               std::vector<Violation>& out, std::vector<long>& lines);

}  // namespace liqsph::api::detail
