#include "api/result_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "api/svg_plot.hpp"

namespace liqsph::api {

namespace {

constexpr std::size_t kMaxCurves = 6;

std::string fmt_time(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "t = %.3g s", t);
  return b;
}

// Rows of one probe's samples, in time order
std::vector<const ProbeSample*> rows_of(std::size_t probe, const std::vector<ProbeSample>& samples) {
  std::vector<const ProbeSample*> rows;
  for (const ProbeSample& s : samples)
    if (s.probe == probe) rows.push_back(&s);
  std::stable_sort(rows.begin(), rows.end(), [](const ProbeSample* a, const ProbeSample* b) { return a->time < b->time; });
  return rows;
}

void line_views(const std::string& title, const ProbeLayout& p, const std::vector<const ProbeSample*>& rows,
                std::vector<ResultPlot>& out) {
  const std::size_t n = p.coordinates.size() / 3;
  if (n < 2 || rows.empty()) return;
  // along the axis the line runs on; a vertical line puts height on the vertical axis
  const double dx = p.coordinates[3 * (n - 1)] - p.coordinates[0], dy = p.coordinates[3 * (n - 1) + 1] - p.coordinates[1];
  const bool vertical = std::abs(dy) > std::abs(dx);
  const int axis = vertical ? 1 : 0;
  // up to kMaxCurves rows evenly through the record, the last included
  std::vector<std::size_t> picks;
  for (std::size_t k = 0; k < kMaxCurves; ++k) {
    const std::size_t r = rows.size() == 1 ? 0 : (rows.size() - 1) * k / (kMaxCurves - 1);
    if (picks.empty() || picks.back() != r) picks.push_back(r);
  }
  // the kernel support each point sees (1 inside the fluid): a point outside it is left out
  std::size_t support = 0;
  bool has_support = false;
  for (const ProbeQuantity& q : p.quantities) {
    if (q.name == "support") {
      has_support = true;
      break;
    }
    support += static_cast<std::size_t>(q.width);
  }
  std::size_t offset = 0;
  for (const ProbeQuantity& q : p.quantities) {
    if (q.name != "support" && static_cast<std::size_t>(q.width) == n) {
      Plot plot;
      plot.title = title + ": " + q.name + " along " + p.name;
      const std::string where = vertical ? "y (m)" : "x (m)";
      plot.x_label = vertical ? q.name : where;
      plot.y_label = vertical ? where : q.name;
      for (std::size_t r : picks) {
        PlotSeries s{fmt_time(rows[r]->time), {}, true, n <= 40};
        for (std::size_t i = 0; i < n; ++i) {
          const double v = rows[r]->values[offset + i], c = p.coordinates[3 * i + axis];
          if (has_support && !(rows[r]->values[support + i] >= 0.5)) continue;
          if (std::isfinite(v)) s.points.push_back(vertical ? PlotPoint{v, c, true, ""} : PlotPoint{c, v, true, ""});
        }
        plot.series.push_back(std::move(s));
      }
      plot.note = "SPH-interpolated at the line's " + std::to_string(n) +
                  " fixed points; where the kernel support is under half full (no fluid), no point";
      out.push_back({p.name + "-" + q.name, render_svg(plot)});
    }
    offset += static_cast<std::size_t>(q.width);
  }
}

void history_views(const std::string& title, const ProbeLayout& p, const std::vector<const ProbeSample*>& rows,
                   std::vector<ResultPlot>& out) {
  if (rows.empty()) return;
  static const char* axes[] = {"x", "y", "z"};
  std::size_t offset = 0;
  for (const ProbeQuantity& q : p.quantities) {
    Plot plot;
    plot.title = title + ": " + q.name + " of " + p.name;
    plot.x_label = "t (s)";
    plot.y_label = q.name + (q.unit.empty() ? "" : " (" + q.unit + ")");
    for (int c = 0; c < q.width && c < 3; ++c) {
      PlotSeries s{q.width > 1 ? q.name + "_" + axes[c] : q.name, {}, true, false};
      // at most ~2000 points a curve: a long record is thinned evenly
      const std::size_t stride = std::max<std::size_t>(1, rows.size() / 2000);
      for (std::size_t r = 0; r < rows.size(); r += stride) {
        const double v = rows[r]->values[offset + static_cast<std::size_t>(c)];
        if (std::isfinite(v)) s.points.push_back({rows[r]->time, v, true, ""});
      }
      plot.series.push_back(std::move(s));
    }
    out.push_back({p.name + "-" + q.name + "-history", render_svg(plot)});
    offset += static_cast<std::size_t>(q.width);
  }
}

}  // namespace

std::vector<ResultPlot> result_plots(const std::string& case_name, const std::vector<ProbeLayout>& probes,
                                     const std::vector<ProbeSample>& samples) {
  std::vector<ResultPlot> out;
  for (std::size_t p = 0; p < probes.size(); ++p) {
    const auto rows = rows_of(p, samples);
    if (probes[p].kind == "line") line_views(case_name, probes[p], rows, out);
    else history_views(case_name, probes[p], rows, out);
  }
  return out;
}

}  // namespace liqsph::api
