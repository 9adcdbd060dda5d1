#include "deploy/experiment/method_comparison.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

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
  c.signed_rank = WilcoxonSignedRank(paired_finals[0], paired_finals[1]);
  return c;
}

std::vector<MethodComparison> AblationComparisons(const std::vector<Row>& rows,
                                                  const Summary& summary) {
  std::vector<MethodComparison> comparisons;
  for (const auto& [method, points] : summary) {
    if (method.kind == ExperimentMethod::Kind::kClrvis &&
        method.ablation != ExperimentMethod::Ablation::kNone) {
      comparisons.push_back(CompareAtEqualTime(rows, ExperimentMethod::Clrvis(), method));
    }
  }
  return comparisons;
}

std::vector<MethodComparison> NoiseComparisons(const std::vector<Row>& rows,
                                               const Summary& summary) {
  std::vector<MethodComparison> comparisons;
  bool noisy = false;
  for (const auto& [method, points] : summary) {
    if (method.kind == ExperimentMethod::Kind::kClrvis &&
        method.ablation == ExperimentMethod::Ablation::kNone && method.ranked_clusters == 0) {
      comparisons.push_back(CompareAtEqualTime(rows, method, ExperimentMethod::Drlhp()));
      noisy = noisy || method.noise_percent > 0;
    }
  }
  if (!noisy) comparisons.clear();
  return comparisons;
}

std::string ComparisonTable(const std::vector<MethodComparison>& comparisons,
                            const std::string& verdict, const std::string& label_heading,
                            const std::vector<std::string>& labels) {
  const bool labelled = labels.size() == comparisons.size() && !labels.empty();
  std::ostringstream r;
  char line[640];
  if (labelled) r << "| " << label_heading << " ";
  r << "| a | b | seeds | a final | b final | a - b (paired mean over the grid) [95%] | paired p "
       "(a > b) | Cohen's d [95%] | "
    << verdict << " |\n"
    << (labelled ? "|---" : "") << "|---|---|---|---|---|---|---|---|---|\n";
  auto interval = [](const BootstrapInterval& i, const char* format) {
    if (!i.valid) return std::string("-");
    char text[160];
    const std::string f = std::string(format) + " [" + format + ", " + format + "]";
    std::snprintf(text, sizeof(text), f.c_str(), i.estimate, i.low, i.high);
    return std::string(text);
  };
  for (size_t k = 0; k < comparisons.size(); ++k) {
    const MethodComparison& c = comparisons[k];
    if (!c.comparable()) continue;
    const Describe fa = DescribeSample(c.finals[0]), fb = DescribeSample(c.finals[1]);
    char p[32] = "-";
    if (c.paired.valid) std::snprintf(p, sizeof(p), "%.4f", c.paired.p_greater);
    if (labelled) r << "| " << labels[k] << " ";
    std::snprintf(
        line, sizeof(line), "| %s | %s | %zu | %.3f ± %.3f | %.3f ± %.3f | %s | %s | %s | %s |\n",
        c.a.Name().c_str(), c.b.Name().c_str(), c.paired_seeds, fa.mean, fa.se, fb.mean, fb.se,
        interval(c.paired_diff, "%.3f").c_str(), p, interval(c.effect, "%.2f").c_str(),
        !c.paired_diff.valid ? "-"
        : c.paired_holds()   ? "yes"
                             : "no");
    r << line;
  }
  return r.str();
}

}  // namespace clrvis::cli
