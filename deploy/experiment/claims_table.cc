#include "deploy/experiment/claims_table.h"

#include <cmath>
#include <sstream>

#include "deploy/experiment/long_term_tables.h"
#include "deploy/experiment/map_tables.h"
#include "deploy/experiment/method_comparison.h"
#include "deploy/experiment/speed_up_interval.h"
#include "deploy/experiment/table_cells.h"

namespace clrvis::cli {
namespace {

// the paper's answers (its section 5 and Figures 3-5)
struct PaperClaims {
  const char* env;
  bool h1_better;   // H1 supported (false: even)
  double speed_up;  // long-term, to DRLHP's optimum (0: none reported)
  const char* speed_up_text;
};
constexpr PaperClaims kPaper[] = {
    {"reacher", true, 3345.0 / 1330.0, "2.5x (3345 s against 1330 s)"},
    {"half_cheetah", true, 12489.0 / 1800.0, "7x (12489 s against 1800 s)"},
    {"swimmer", false, 0, ""},
};

const PaperClaims* PaperFor(const std::string& env) {
  for (const PaperClaims& p : kPaper) {
    if (env == p.env) return &p;
  }
  return nullptr;
}

// `how`: how the folder charges human time ("" for the configs' 3 s a comparison)
std::string H1Row(const ExperimentData& e, const PaperClaims& paper, const std::string& how) {
  const MethodComparison c =
      CompareAtEqualTime(e.rows, ExperimentMethod::Clrvis(), ExperimentMethod::Drlhp());
  if (!c.comparable()) return "";
  const bool better = c.paired_holds(), worse = c.paired_reversed();
  const char* here = better ? "CLRVis better at 95%" : worse ? "DRLHP better at 95%" : "even";
  const char* verdict = paper.h1_better ? (better ? "reproduced" : "not reproduced")
                                        : (!better && !worse ? "reproduced" : "not reproduced");
  std::ostringstream r;
  r << "| H1 on " << e.env << how << ": CLRVis recovers better rewards than DRLHP in the same "
    << "human time | " << (paper.h1_better ? "CLRVis better" : "even") << " | " << e.name << ": "
    << here << "; CLRVis - DRLHP over the grid " << Interval(c.paired_diff, "%.3f") << ", paired p "
    << (c.paired.valid ? Format("%.4f", c.paired.p_greater) : "-")
    << " (the finals), CLRVis ends ahead on " << c.signed_rank.ahead << " of " << c.paired_seeds
    << " seeds | " << verdict << " |\n";
  return r.str();
}

std::string H2Row(const ExperimentData& e, const H2Comparison& largest) {
  const char* here = largest.drlhp_better()  ? "DRLHP better at 95%"
                     : largest.drlhp_worse() ? "DRLHP worse at 95%"
                                             : "indistinguishable";
  std::ostringstream r;
  r << "| H2 on " << e.env << ": DRLHP given more human time ends similar or better | similar "
    << "(DRLHP slightly worse) | " << e.name << ": " << largest.drlhp.Name() << " ("
    << std::lround(largest.drlhp_seconds) << " s) against CLRVis ("
    << std::lround(largest.clrvis_seconds) << " s): " << here << ", DRLHP - CLRVis "
    << Interval(largest.change, "%.3f") << " | "
    << (largest.drlhp_worse() ? "not reproduced" : "reproduced") << " |\n";
  return r.str();
}

std::string SpeedUpRow(const ExperimentData& e, const PaperClaims& paper) {
  const SpeedUpInterval s = BootstrapSpeedUp(e.rows);
  if (!s.ratio.valid) return "";
  const BootstrapInterval& i = s.ratio;
  const bool sure = i.low > 1, holds = i.low <= paper.speed_up && paper.speed_up <= i.high;
  const char* verdict = sure && holds    ? "reproduced"
                        : sure           ? "partly (faster at 95%, by another factor)"
                        : i.estimate > 1 ? "partly (faster in the mean, not at 95%)"
                                         : "not reproduced";
  std::ostringstream r;
  r << "| The speed-up to DRLHP's optimum on " << e.env << " | " << paper.speed_up_text << " | "
    << e.name << ": "
    << (i.estimate > 0 ? Format("%.2f", i.estimate) + "x" : "CLRVis never gets there, 0x") << " ["
    << Format("%.2f", i.low) << "x, " << Format("%.2f", i.high)
    << "x] over seeds; CLRVis gets there in " << Format("%.0f", 100 * s.share_reached)
    << "% of the resamples | " << verdict << " |\n";
  return r.str();
}

std::string ProgressionRow(const ExperimentData& e) {
  const MapProgress at4 = ProgressAt(e, 4);
  if (at4.last < 4 || at4.reward.at.size() < 2) return "";
  const MapProgress last = ProgressAt(e, at4.last);
  const BootstrapInterval rise = PairedChange(at4.reward), fall = PairedChange(last.gap);
  const bool rose = rise.valid && rise.low > 0, closer = fall.valid && fall.high < 0;
  std::ostringstream r;
  r << "| The t-SNE progression on " << e.env << ": the maps' states rise in reward and similar "
    << "rewards come together | a large rise by round 4, closer groups | " << e.name
    << ": the states' mean oracle reward " << Interval(rise, "%.3f") << " by round 4, the gap "
    << "ratio " << Interval(fall, "%.3f") << " by round " << at4.last << " | "
    << (rose && closer   ? "reproduced"
        : rose || closer ? "partly"
                         : "not reproduced")
    << " |\n";
  return r.str();
}

}  // namespace

std::string ClaimsTable(const std::vector<ExperimentData>& experiments) {
  std::string h1, h2, speed_up, tsne;
  for (const ExperimentData& e : experiments) {
    const PaperClaims* paper = PaperFor(e.env);
    if (paper == nullptr) continue;
    if (e.name == e.env + "-modelled") {  // the same, a comparison charged by the model too
      h1 += H1Row(e, *paper, ", both methods charged by the human-time model");
    }
    if (e.name == e.env) {  // the short-term comparison
      h1 += H1Row(e, *paper, "");
      tsne += ProgressionRow(e);
    }
    const std::vector<H2Comparison> h2s = H2Comparisons(e);
    if (!h2s.empty()) {
      h2 += H2Row(e, h2s.back());  // the largest budget
      if (paper->speed_up > 0) speed_up += SpeedUpRow(e, *paper);
    }
  }
  const std::string rows = h1 + h2 + speed_up + tsne;
  if (rows.empty()) return "";
  return "### The paper's claims, measured\n\nEach verdict by the rule of "
         "deploy/experiment/claims_table.h, from the tables below.\n\n"
         "| claim | the paper | here | verdict |\n|---|---|---|---|\n" +
         rows + "\n";
}

}  // namespace clrvis::cli
