#include "deploy/experiment/long_term_tables.h"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace clrvis::cli {
namespace {

bool LongTerm(const ExperimentMethod& m) {
  return m == ExperimentMethod::Clrvis() || m.drlhp_total > 0;
}

}  // namespace

std::vector<H2Comparison> H2Comparisons(const ExperimentData& e) {
  std::vector<H2Comparison> out;
  const std::map<int, Row> clrvis = LastRounds(e.rows, ExperimentMethod::Clrvis());
  if (clrvis.empty()) return out;
  std::set<ExperimentMethod> budgets;  // in the methods' order: by budget
  for (const Row& row : e.rows) {
    if (row.method.drlhp_total > 0) budgets.insert(row.method);
  }
  for (const ExperimentMethod& method : budgets) {
    H2Comparison c;
    c.drlhp = method;
    std::vector<double> seconds, clrvis_seconds;
    for (const auto& [seed, last] : LastRounds(e.rows, method)) {
      const auto other = clrvis.find(seed);
      if (other == clrvis.end()) continue;
      c.finals.at.push_back(last.oracle_return);
      c.finals.from.push_back(other->second.oracle_return);
      seconds.push_back(last.human_seconds);
      clrvis_seconds.push_back(other->second.human_seconds);
    }
    if (c.finals.at.size() < 2) continue;
    c.drlhp_seconds = DescribeSample(seconds).mean;
    c.clrvis_seconds = DescribeSample(clrvis_seconds).mean;
    c.change = PairedChange(c.finals);
    c.paired = PairedTTest(c.finals.at, c.finals.from);
    c.signed_rank = WilcoxonSignedRank(c.finals.at, c.finals.from);
    out.push_back(std::move(c));
  }
  return out;
}

std::string H2Table(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  bool any = false;
  std::vector<Runs> seen;
  for (const ExperimentData& e : experiments) {
    const std::vector<H2Comparison> comparisons = H2Comparisons(e);
    if (comparisons.empty() || !FirstTime(&seen, RunsOf(e, LongTerm))) continue;
    for (const H2Comparison& c : comparisons) {
      any = true;
      const char* verdict = !c.change.valid || !c.paired.valid ? "-"
                            : c.drlhp_better()                 ? "DRLHP better"
                            : c.drlhp_worse()                  ? "DRLHP worse"
                                                               : "indistinguishable";
      r << "| " << e.name << " | " << c.drlhp.Name() << " | " << c.finals.at.size() << " | "
        << std::lround(c.drlhp_seconds) << " | " << MeanSeCell(c.finals.from, "%.3f") << " ("
        << std::lround(c.clrvis_seconds) << " s) | " << PairedCells(c.finals, c.change, "%.3f", +1)
        << " | " << SignedRankCells(c.signed_rank, c.finals.at.size()) << " | " << verdict
        << " |\n";
    }
  }
  return any ? "\n### H2: DRLHP given more human time against CLRVis (long-term)\n\nEach method's "
               "return at its last round, seed by seed; better or worse at 95%: the paired "
               "interval clear of 0 and the paired one-sided test too. H2 holds where DRLHP is "
               "not worse.\n\n"
               "| experiment | drlhp | seeds | its human seconds | clrvis final (its seconds) "
               "| drlhp final | drlhp - clrvis, paired [95%] | p (drlhp above) | seeds DRLHP "
               "ends ahead | signed-rank p | at 95% |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|\n" +
                   r.str()
             : "";
}

}  // namespace clrvis::cli
