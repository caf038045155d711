#include "api/base_shaking_mapping.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>

#include "api/json_pointer.hpp"

namespace liqsph::api::detail {

using nlohmann::json;

namespace {

constexpr double kMaxAcceleration = 1000.0;  // m/s^2, as the schema's bound on g
constexpr std::size_t kMaxRows = 1000000;    // a 100 s record at 10 kHz

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// Strict number: the whole field, finite or not (the caller says which it must be).
bool parse_number(const std::string& field, double& v) {
  if (field.empty()) return false;
  char* end = nullptr;
  v = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size();
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string cur;
  bool any = false;
  for (char c : line) {
    if (c == ',' || c == ';' || c == '\t' || c == ' ' || c == '\r') {
      // commas and semicolons delimit empty fields too; runs of blanks do not
      if (c == ',' || c == ';' || !cur.empty()) fields.push_back(cur), any = true;
      cur.clear();
      continue;
    }
    cur += c;
  }
  if (!cur.empty() || (any && !line.empty() && (line.back() == ',' || line.back() == ';'))) fields.push_back(cur);
  return fields;
}

double time_factor(const std::string& unit) { return unit == "ms" ? 1e-3 : 1.0; }

double acceleration_factor(const std::string& unit) {
  if (unit == "cm/s2" || unit == "gal") return 0.01;
  if (unit == "g") return 9.80665;  // standard gravity (CGPM 1901), as strong-motion records use
  return 1.0;                       // m/s2
}

// Rows -> the record, every problem to `out`. `where(k)` locates row k in messages.
template <class Where>
RecordShaking rows_to_record(const std::vector<std::vector<double>>& rows, int dimension, const json& units,
                             double scale, const std::string& pointer, const Where& where,
                             std::vector<Violation>& out) {
  RecordShaking r;
  if (rows.size() < 2) {
    out.push_back({pointer, "record", "holds " + std::to_string(rows.size()) +
                                          " row(s): a record needs at least two (time, acceleration) rows"});
    return r;
  }
  if (rows.size() > kMaxRows) {
    out.push_back({pointer, "record", "holds " + std::to_string(rows.size()) + " rows, more than the " +
                                          std::to_string(kMaxRows) + " a record may have"});
    return r;
  }
  const double tf = time_factor(units.value("time", "s"));
  const double af = acceleration_factor(units.at("acceleration").get<std::string>()) * scale;
  const std::size_t width = rows.front().size();
  if (width < 2 || width > static_cast<std::size_t>(dimension) + 1) {
    out.push_back({pointer, "dimension",
                   where(0) + " has " + std::to_string(width) + " values: a row is the time and 1 to " +
                       std::to_string(dimension) + " acceleration components in a " + std::to_string(dimension) +
                       "D case"});
    return r;
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& row = rows[k];
    if (row.size() != width) {
      out.push_back({pointer, "record",
                     where(k) + " has " + std::to_string(row.size()) + " values, the first row " +
                         std::to_string(width) + ": every row holds the same columns"});
      return r;
    }
    bool finite = true;
    for (double v : row) finite = finite && std::isfinite(v);
    if (!finite) {
      out.push_back({pointer, "record", where(k) + " holds a value that is not a finite number"});
      continue;
    }
    const double t = row[0] * tf;
    if (t < 0) out.push_back({pointer, "record", where(k) + ": time " + num(row[0]) + " is negative (shift the record with 'start')"});
    if (!r.time.empty() && !(t > r.time.back()))
      out.push_back({pointer, "record",
                     where(k) + ": time " + num(row[0]) + " is not after the previous row's; times must increase"});
    ShakePoint a{};
    double a2 = 0;
    for (std::size_t d = 1; d < row.size(); ++d) a[d - 1] = row[d] * af, a2 += a[d - 1] * a[d - 1];
    if (std::sqrt(a2) > kMaxAcceleration)
      out.push_back({pointer, "record",
                     where(k) + ": |a| = " + num(std::sqrt(a2)) + " m/s^2 is beyond " + num(kMaxAcceleration) +
                         " m/s^2 (check the acceleration unit)"});
    r.time.push_back(t);
    r.acceleration.push_back(a);
  }
  return r;
}

}  // namespace

std::vector<std::vector<double>> read_csv_rows(const std::string& text, const std::string& pointer,
                                               std::vector<Violation>& out, std::vector<long>& lines) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  long line_no = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto fields = split_fields(line.substr(first));
    std::vector<double> row;
    std::string bad;
    for (const auto& f : fields) {
      double v = 0;
      if (!parse_number(f, v)) {
        bad = f;
        break;
      }
      row.push_back(v);
    }
    if (!bad.empty() || fields.empty()) {
      double ignored = 0;
      if (header_allowed && !fields.empty() && !parse_number(fields.front(), ignored)) {
        header_allowed = false;  // a header line: its first field is a name, not a time
        continue;
      }
      out.push_back({pointer, "record", "line " + std::to_string(line_no) + ": '" + (bad.empty() ? line : bad) +
                                            "' is not a number"});
      if (out.size() >= 20) return rows;  // enough to see the pattern
      continue;
    }
    header_allowed = false;
    rows.push_back(std::move(row));
    lines.push_back(line_no);
    if (rows.size() > kMaxRows) break;
  }
  return rows;
}

BaseShakingSpec map_base_shaking(const json& block, int dimension, const std::string& pointer) {
  BaseShakingSpec s;
  std::vector<Violation> out;
  s.start = block.value("start", 0.0);
  if (block.contains("sinusoid")) {
    const json& j = block["sinusoid"];
    s.form = BaseShakingSpec::Form::Sinusoid;
    SinusoidShaking& sn = s.sinusoid;
    const json& amp = j.at("amplitude");
    for (std::size_t d = 0; d < 3 && d < amp.size(); ++d) sn.amplitude[d] = amp[d].get<double>();
    sn.frequency = j.at("frequency").get<double>();
    sn.duration = j.at("duration").get<double>();
    // one period by default: the motion starts and ends without a jump
    sn.ramp = j.value("ramp", 1.0 / sn.frequency);
    sn.phase = j.value("phase_deg", 0.0) * std::numbers::pi / 180.0;
    if (sn.ramp > 0.5 * sn.duration) {
      if (j.contains("ramp"))
        out.push_back({pointer + "/sinusoid/ramp", "bounds",
                       "ramp " + num(sn.ramp) + " s is longer than half the duration (" + num(0.5 * sn.duration) +
                           " s): the tapers at both ends would overlap"});
      else
        sn.ramp = 0.5 * sn.duration;  // the default for a motion shorter than two periods
    }
  } else {
    const json& j = block.at("record");
    const std::string rp = pointer + "/record";
    s.form = BaseShakingSpec::Form::Record;
    if (j.contains("file"))
      out.push_back({rp + "/file", "record_file",
                     "a record file is read by the liqsph command line (relative to the case file), which sends "
                     "its text as 'csv'; a case sent to the service gives the rows as 'csv' text or 'samples'"});
    const double scale = j.value("scale", 1.0);
    if (j.contains("csv")) {
      std::vector<long> lines;
      const auto rows = read_csv_rows(j["csv"].get<std::string>(), rp + "/csv", out, lines);
      if (out.empty())
        s.record = rows_to_record(rows, dimension, j.at("units"), scale, rp + "/csv",
                                  [&](std::size_t k) { return "line " + std::to_string(lines[k]); }, out);
    } else if (j.contains("samples")) {
      std::vector<std::vector<double>> rows;
      for (const auto& row : j["samples"]) rows.push_back(row.get<std::vector<double>>());
      s.record = rows_to_record(rows, dimension, j.at("units"), scale, rp + "/samples",
                                [](std::size_t k) { return "sample " + std::to_string(k); }, out);
    }
  }
  if (!out.empty()) throw ValidationError(std::move(out));
  return s;
}

}  // namespace liqsph::api::detail
