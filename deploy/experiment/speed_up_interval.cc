#include "deploy/experiment/speed_up_interval.h"

#include <cmath>
#include <map>

namespace clrvis::cli {

SpeedUpInterval BootstrapSpeedUp(const std::vector<Row>& rows, int resamples, double alpha,
                                 uint64_t seed) {
  using Kind = ExperimentMethod::Kind;
  SpeedUpInterval out;
  // the feedback methods' rows by seed (the oracle's play no part in a speed-up)
  std::map<int, std::vector<Row>> by_seed;
  bool clrvis = false, drlhp = false;
  for (const Row& r : rows) {
    if (!r.method.takes_feedback()) continue;
    by_seed[r.seed].push_back(r);
    clrvis = clrvis || r.method == ExperimentMethod::Clrvis();
    drlhp = drlhp || r.method.kind == Kind::kDrlhp;
  }
  if (!clrvis || !drlhp || by_seed.size() < 2) return out;
  std::vector<const std::vector<Row>*> seeds;
  for (const auto& [s, seed_rows] : by_seed) seeds.push_back(&seed_rows);
  int calls = 0, reached = 0;
  auto speed_up = [&](const std::vector<size_t>& drawn) {
    std::vector<Row> sample;
    for (size_t k = 0; k < drawn.size(); ++k) {
      for (Row r : *seeds[drawn[k]]) {
        r.seed = static_cast<int>(k);  // a seed drawn twice counts twice
        sample.push_back(r);
      }
    }
    const Summary summary = Summarise(sample);
    ExperimentMethod best_drlhp;
    const double best = BestMean(summary, Kind::kDrlhp, &best_drlhp);
    const SpeedUp s = SpeedUpAt(summary, best);
    if (calls++ > 0 && s.valid) ++reached;  // the first call is the estimate
    return std::isfinite(best) && s.valid ? s.ratio : 0.0;
  };
  out.ratio = BootstrapOverSeeds(seeds.size(), speed_up, resamples, alpha, seed);
  out.share_reached = resamples > 0 ? static_cast<double>(reached) / resamples : 0;
  return out;
}

}  // namespace clrvis::cli
