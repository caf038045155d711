// Quantities of interest of a study member (issue 10 §1-§2): a probe's time series reduced to
// one number, or an error against an analytic reference the code provides. The recorder is
// a ResultSink that watches a run's outputs (and hands them on to another sink, if given),
// so a member's quantities come from exactly what the run recorded.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/case_spec.hpp"
#include "core/results.hpp"
#include "core/studies/reference_errors.hpp"

namespace liqsph::studies {

enum class Reduction { Final, Max, Min, TimeOfMax, AtTime };

struct QuantitySpec {
  std::string name;
  // a probe quantity
  std::string probe;
  std::string field;        // empty: the probe's first quantity
  int component = 0;        // vector component or line-probe sample
  bool norm = false;        // Euclidean norm of a vector quantity instead of one component
  Reduction reduction = Reduction::Final;
  double time = 0.0;        // for AtTime, s (a snapshot reference: the snapshot nearest it)
  // or an error against a reference (core/studies/reference_errors.hpp): from the last
  // snapshot (which needs position, kind and velocity or pressure among its fields), or for
  // MartinMoyce from the first surge_front probe
  Reference reference = Reference::None;
};

const char* reduction_name(Reduction r);
class QuantityRecorder : public ResultSink {
 public:
  // `inner` (may be null) receives every call unchanged, before the recorder looks at it.
  QuantityRecorder(const CaseSpec& spec, std::vector<QuantitySpec> quantities, ResultSink* inner = nullptr);

  void begin(const RunHeader& header) override;
  void snapshot(const SnapshotView& snap) override;
  void probe_samples(const std::vector<ProbeSample>& samples) override;
  void finish(const RunSummary& summary) override;
  void checkpoint(CheckpointWriter& out) override;
  void resume(const RunHeader& header, const CheckpointReader& in) override;

  const std::vector<QuantitySpec>& quantities() const { return quantities_; }
  // One value per quantity; empty where the run gave none (the reason in problems()).
  std::vector<std::optional<double>> values() const;
  // Why a quantity has no value ("probe 'x' records no 'pressure'", "no snapshot").
  const std::vector<std::string>& problems() const { return problems_; }
  // From the run's header: what the member cost in particles.
  std::size_t fluid_particles() const { return fluid_particles_; }

 private:
  struct Track {
    long probe = -1;   // index into the header's probes
    long offset = -1;  // first value of the quantity in a sample's values
    int width = 1;
    bool seen = false;
    double final = 0, max = 0, min = 0, t_max = 0;
    double prev_t = 0, prev_x = 0;
    std::optional<double> at_time;
  };

  CaseSpec spec_;
  std::vector<QuantitySpec> quantities_;
  ResultSink* inner_;
  std::vector<Track> tracks_;
  std::vector<std::optional<double>> reference_values_;
  std::vector<double> reference_gaps_;  // AtTime references: |snapshot time - time| of the value kept
  std::vector<std::string> problems_;
  double last_snapshot_time_ = -1.0;
  std::size_t fluid_particles_ = 0;
  long front_probe_ = -1;                            // the first surge_front probe
  std::vector<std::pair<double, double>> front_;     // its (t, x) samples
};

}  // namespace liqsph::studies
