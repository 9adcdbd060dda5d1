#include "deploy/experiment/method_comparison.h"

#include <cmath>
#include <map>

namespace clrvis::cli {

MethodComparison CompareAtEqualTime(const std::vector<Row>& rows, const ExperimentMethod& a,
                                    const ExperimentMethod& b) {
  MethodComparison c;
  c.a = a;
  c.b = b;
  std::map<int, std::map<int, double>> by_seed[2];  // method -> seed -> round -> return
  for (const Row& row : rows) {
    if (std::isnan(row.oracle_return)) continue;
    if (row.method == a) by_seed[0][row.seed][row.round] = row.oracle_return;
    if (row.method == b) by_seed[1][row.seed][row.round] = row.oracle_return;
  }
  if (by_seed[0].empty() || by_seed[1].empty()) return c;
  // the rounds every seed of both has
  for (const auto& [round, value] : by_seed[0].begin()->second) {
    if (round == kBeforeFeedback) continue;  // shared by both: no difference to test
    bool everywhere = true;
    for (const auto& method : by_seed) {
      for (const auto& [seed, runs] : method) everywhere = everywhere && runs.count(round);
    }
    if (everywhere) c.grid.push_back(round);
  }
  if (c.grid.empty()) return c;
  auto run_of = [&c](const std::map<int, double>& rounds) {
    std::vector<double> run;
    for (int round : c.grid) run.push_back(rounds.at(round));
    return run;
  };
  std::vector<std::vector<double>> runs[2];
  for (int m = 0; m < 2; ++m) {
    for (const auto& [seed, rounds] : by_seed[m]) {
      runs[m].push_back(run_of(rounds));
      c.finals[m].push_back(runs[m].back().back());
    }
  }
  c.diff = BootstrapMeanDifference(runs[0], runs[1]);
  c.welch = WelchTest(c.finals[0], c.finals[1]);
  c.effect = CohensD(c.finals[0], c.finals[1]);
  // paired by seed: the seeds both methods ran
  std::vector<std::vector<double>> paired_runs[2];
  std::vector<double> paired_finals[2];
  for (const auto& [seed, rounds] : by_seed[0]) {
    const auto other = by_seed[1].find(seed);
    if (other == by_seed[1].end()) continue;
    paired_runs[0].push_back(run_of(rounds));
    paired_runs[1].push_back(run_of(other->second));
    for (int m = 0; m < 2; ++m) paired_finals[m].push_back(paired_runs[m].back().back());
  }
  c.paired_seeds = paired_finals[0].size();
  c.paired_diff = PairedBootstrapMeanDifference(paired_runs[0], paired_runs[1]);
  c.paired = PairedTTest(paired_finals[0], paired_finals[1]);
  return c;
}

}  // namespace clrvis::cli
