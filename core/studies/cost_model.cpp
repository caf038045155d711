#include "core/studies/cost_model.hpp"

#include <algorithm>
#include <cmath>

namespace liqsph::studies {

void CostModel::add(const CostRecord& r) {
  if (r.wall_seconds >= kMinWallSeconds && r.particle_steps > 0 && std::isfinite(r.wall_seconds)) records_.push_back(r);
}

double CostModel::builtin_rate(int dimension, int threads) {
  const double per_thread = dimension == 3 ? 2.5e5 : 1.0e6;
  return per_thread * std::max(1, threads) * (threads > 1 ? 0.8 : 1.0);  // ~80 % parallel efficiency
}

CostPrediction CostModel::predict(const std::string& key, int dimension, const std::string& kernel, int threads,
                                  double particle_steps) const {
  struct Level {
    const char* basis;
    double widen;  // another pipeline, kernel or dimension does other work per particle-step
    bool (*match)(const CostRecord&, const std::string&, int, const std::string&);
  };
  static const Level levels[] = {
      {"same pipeline", 1.0, [](const CostRecord& r, const std::string& k, int, const std::string&) { return r.key == k; }},
      {"same kernel", 1.5, [](const CostRecord& r, const std::string&, int d, const std::string& kern) {
         return r.dimension == d && r.kernel == kern;
       }},
      {"same dimension", 2.0, [](const CostRecord& r, const std::string&, int d, const std::string&) { return r.dimension == d; }},
      {"any", 3.0, [](const CostRecord&, const std::string&, int, const std::string&) { return true; }},
  };
  CostPrediction p;
  for (const Level& level : levels) {
    std::vector<double> logs;
    for (const CostRecord& r : records_)
      if (r.threads == threads && level.match(r, key, dimension, kernel)) logs.push_back(std::log(r.particle_steps / r.wall_seconds));
    if (logs.size() < kMinSamples) continue;
    double mean = 0;
    for (double l : logs) mean += l;
    mean /= static_cast<double>(logs.size());
    double var = 0;
    for (double l : logs) var += (l - mean) * (l - mean);
    const double sigma = std::sqrt(var / static_cast<double>(logs.size() - 1));
    p.rate = std::exp(mean);
    p.factor = std::max(kMinFactor, std::exp(2 * sigma)) * level.widen;
    p.samples = logs.size();
    p.basis = level.basis;
    break;
  }
  if (p.samples == 0) {
    p.rate = builtin_rate(dimension, threads);
    p.factor = 4.0;
    p.basis = "built-in";
  }
  p.wall_seconds = particle_steps / p.rate;
  p.low = p.wall_seconds / p.factor;
  p.high = p.wall_seconds * p.factor;
  return p;
}

}  // namespace liqsph::studies
