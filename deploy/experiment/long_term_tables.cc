#include "deploy/experiment/long_term_tables.h"

#include <cmath>
#include <map>
#include <sstream>

#include "deploy/experiment/table_cells.h"

namespace clrvis::cli {

std::string H2Table(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  bool any = false;
  std::vector<Runs> seen;
  for (const ExperimentData& e : experiments) {
    auto long_term = [](const ExperimentMethod& m) {
      return m == ExperimentMethod::Clrvis() || m.drlhp_total > 0;
    };
    // method -> seed -> (last round, its return, its human seconds)
    struct Last {
      int round = -2;
      double value = 0, seconds = 0;
    };
    std::map<ExperimentMethod, std::map<int, Last>> last;
    for (const Row& row : e.rows) {
      if (!long_term(row.method)) continue;
      Last& l = last[row.method][row.seed];
      if (row.round > l.round) l = {row.round, row.oracle_return, row.human_seconds};
    }
    const auto clrvis = last.find(ExperimentMethod::Clrvis());
    if (clrvis == last.end() || last.size() < 2 || !FirstTime(&seen, RunsOf(e, long_term))) {
      continue;
    }
    for (const auto& [method, by_seed] : last) {
      if (method.drlhp_total == 0) continue;
      PairedValues v;
      std::vector<double> seconds, clrvis_seconds;
      for (const auto& [seed, l] : by_seed) {
        const auto c = clrvis->second.find(seed);
        if (c == clrvis->second.end()) continue;
        v.at.push_back(l.value);
        v.from.push_back(c->second.value);
        seconds.push_back(l.seconds);
        clrvis_seconds.push_back(c->second.seconds);
      }
      if (v.at.size() < 2) continue;
      any = true;
      // at 95% as H1's verdicts are: the paired interval clear of 0 and the paired test too
      const BootstrapInterval change = PairedChange(v);
      const TTest test = PairedTTest(v.at, v.from);
      const char* verdict = !change.valid || !test.valid               ? "-"
                            : change.low > 0 && test.p_greater < 0.05  ? "DRLHP better"
                            : change.high < 0 && test.p_greater > 0.95 ? "DRLHP worse"
                                                                       : "indistinguishable";
      r << "| " << e.name << " | " << method.Name() << " | " << v.at.size() << " | "
        << std::lround(DescribeSample(seconds).mean) << " | " << MeanSeCell(v.from, "%.3f") << " ("
        << std::lround(DescribeSample(clrvis_seconds).mean) << " s) | "
        << PairedCells(v, change, "%.3f", +1) << " | "
        << SignedRankCells(WilcoxonSignedRank(v.at, v.from), v.at.size()) << " | " << verdict
        << " |\n";
    }
  }
  return any ? "\n### H2: DRLHP given more human time against CLRVis (long-term)\n\nEach method's "
               "return at its last round, seed by seed; better or worse at 95%: the paired "
               "interval clear of 0 and the paired one-sided test too. H2 holds where DRLHP is not "
               "worse.\n\n"
               "| experiment | drlhp | seeds | its human seconds | clrvis final (its seconds) "
               "| drlhp final | drlhp - clrvis, paired [95%] | p (drlhp above) | seeds DRLHP "
               "ends ahead | signed-rank p | at 95% |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|\n" +
                   r.str()
             : "";
}

}  // namespace clrvis::cli
