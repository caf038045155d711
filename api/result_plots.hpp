#pragma once
// Engineering views of a run from its result file (issue 11 §2), as SVG (api/svg_plot.hpp):
//   "<line probe>-<quantity>"   the quantity along the line at up to six times through the
//                               run: for a lateral-spreading case the ground-surface
//                               displacement along the slope ("surface-displacement_x"), or,
//                               for a vertical line, the profile against height at a section
//                               ("section-x1.5m-displacement_x", height on the vertical axis);
//   "<probe>-<quantity>-history" a particle, front or column probe's quantity against time,
//                               one curve per component.
#include <string>
#include <utility>
#include <vector>

#include "core/results.hpp"

namespace liqsph::api {

struct ResultPlot {
  std::string name, svg;
};

// Every view the probes give. `case_name` titles them.
std::vector<ResultPlot> result_plots(const std::string& case_name, const std::vector<ProbeLayout>& probes,
                                     const std::vector<ProbeSample>& samples);

// Keeps what a result file's replay (core/io/results_replay.hpp) gives: the probes and every
// sample, for result_plots().
class ProbeCollector : public ResultSink {
 public:
  std::string case_name;
  std::vector<ProbeLayout> probes;
  std::vector<ProbeSample> samples;
  void begin(const RunHeader& h) override { probes = h.probes, case_name = h.case_name; }
  void snapshot(const SnapshotView&) override {}
  void probe_samples(const std::vector<ProbeSample>& s) override { samples.insert(samples.end(), s.begin(), s.end()); }
  void finish(const RunSummary&) override {}
};

}  // namespace liqsph::api
