#include "deploy/experiment/results_tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "deploy/experiment/agreement_tables.h"
#include "deploy/experiment/break_even_tables.h"
#include "deploy/experiment/claims_table.h"
#include "deploy/experiment/experiment_stats.h"
#include "deploy/experiment/long_term_tables.h"
#include "deploy/experiment/map_tables.h"
#include "deploy/experiment/method_comparison.h"
#include "deploy/experiment/speed_up_interval.h"
#include "deploy/experiment/table_cells.h"

namespace clrvis::cli {
namespace {

constexpr const char* kBegin = "<!-- clrvis tables:";
constexpr const char* kEnd = "<!-- /clrvis tables -->";

bool ClrvisOrDrlhp(const ExperimentMethod& m) {
  return m == ExperimentMethod::Clrvis() || m.kind == ExperimentMethod::Kind::kDrlhp;
}

std::string H1Table(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  r << "| experiment | seeds | clrvis final | drlhp final | clrvis - drlhp over the grid, paired "
       "[95%] | paired p | Welch p | Cohen's d [95%] | seeds CLRVis ends ahead | signed-rank p | "
       "H1 at 95% (unpaired / paired) |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  std::vector<Runs> seen;
  for (const ExperimentData& e : experiments) {
    const MethodComparison c =
        CompareAtEqualTime(e.rows, ExperimentMethod::Clrvis(), ExperimentMethod::Drlhp());
    if (!c.comparable() || !FirstTime(&seen, RunsOf(e, ClrvisOrDrlhp))) continue;
    any = true;
    r << "| " << e.name << " | " << c.paired_seeds << " | " << MeanSeCell(c.finals[0], "%.3f")
      << " | " << MeanSeCell(c.finals[1], "%.3f") << " | " << Interval(c.paired_diff, "%.3f")
      << " | " << (c.paired.valid ? Format("%.4f", c.paired.p_greater) : "-") << " | "
      << (c.welch.valid ? Format("%.4f", c.welch.p_greater) : "-") << " | "
      << Interval(c.effect, "%.2f") << " | " << SignedRankCells(c.signed_rank, c.paired_seeds)
      << " | " << (c.holds() ? "holds" : "does not hold") << " / "
      << (c.paired_holds() ? "holds" : "does not hold") << " |\n";
  }
  return any ? "### H1: CLRVis against DRLHP at equal human time\n\n" + r.str() : "";
}

std::string SpeedUpTable(const std::vector<ExperimentData>& experiments) {
  using Kind = ExperimentMethod::Kind;
  std::ostringstream r;
  r << "| experiment | target | return | first DRLHP there | its seconds | clrvis seconds | "
       "speed-up | over seeds [95%] | resamples CLRVis reaches it in |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  auto seconds = [](const Reach& reach) {
    if (std::isnan(reach.seconds)) return std::string("never");
    return (reach.first_round ? "<= " : "") + std::to_string(std::lround(reach.seconds));
  };
  std::vector<Runs> seen;
  for (const ExperimentData& e : experiments) {
    const Summary summary = Summarise(e.rows);
    ExperimentMethod best_drlhp, best_clrvis;
    const double best = BestMean(summary, Kind::kDrlhp, &best_drlhp);
    // the speed-up is CLRVis's at the config's M (a break-even sweep has none)
    if (!std::isfinite(best) || summary.count(ExperimentMethod::Clrvis()) == 0 ||
        !FirstTime(&seen, RunsOf(e, ClrvisOrDrlhp))) {
      continue;
    }
    any = true;
    auto row = [&](const std::string& target, double value, const std::string& interval) {
      const SpeedUp s = SpeedUpAt(summary, value);
      r << "| " << e.name << " | " << target << " | " << Format("%.4g", value) << " | "
        << (std::isnan(s.other.seconds) ? "-" : s.drlhp.Name()) << " | " << seconds(s.other)
        << " | " << seconds(s.clrvis) << " | "
        << (s.valid ? s.bound + Format("%.2f", s.ratio) + "x" : "-") << " | " << interval << " |\n";
      return s;
    };
    // DRLHP's best re-estimated on every resample of the seeds (speed_up_interval.h)
    const SpeedUpInterval over_seeds = BootstrapSpeedUp(e.rows);
    const std::string interval = over_seeds.ratio.valid
                                     ? "[" + Format("%.2f", over_seeds.ratio.low) + "x, " +
                                           Format("%.2f", over_seeds.ratio.high) + "x] | " +
                                           Format("%.0f", 100 * over_seeds.share_reached) + "%"
                                     : "- | -";
    const SpeedUp s = row("DRLHP's best (" + best_drlhp.Name() + ")", best, interval);
    if (std::isnan(s.clrvis.seconds)) {
      row("CLRVis's best", BestMean(summary, Kind::kClrvis, &best_clrvis), "- | -");
    }
  }
  return any ? "\n### Human seconds to a return, and the speed-up (DRLHP's seconds / "
               "CLRVis's)\n\n" +
                   r.str()
             : "";
}

std::string LabelledComparisons(const std::vector<ExperimentData>& experiments,
                                const std::string& title, const std::string& verdict,
                                std::vector<MethodComparison> (*of)(const std::vector<Row>&,
                                                                    const Summary&)) {
  std::vector<MethodComparison> all;
  std::vector<std::string> labels;
  for (const ExperimentData& e : experiments) {
    for (MethodComparison& c : of(e.rows, Summarise(e.rows))) {
      if (!c.comparable()) continue;
      all.push_back(std::move(c));
      labels.push_back(e.name);
    }
  }
  if (all.empty()) return "";
  return "\n### " + title + "\n\n" + ComparisonTable(all, verdict, "experiment", labels);
}

// The equal-time folders (every feedback method's round within 5% of full CLRVis's human
// seconds: short-term, one time model, ablations, noise): every feedback method's mean return at
// each round, the columns by full CLRVis's human seconds. A folder whose runs are an earlier
// folder's is not repeated; long-term and break-even folders, whose methods spend other
// seconds a round, have their figures.
std::string RoundMeansTable(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  bool any = false;
  std::vector<Runs> seen;
  for (const ExperimentData& e : experiments) {
    const Summary summary = Summarise(e.rows);
    const auto full = summary.find(ExperimentMethod::Clrvis());
    if (full == summary.end() || full->second.size() < 2) continue;
    bool equal_time = true, others = false;
    for (const auto& [method, points] : summary) {
      if (!method.takes_feedback() || method == ExperimentMethod::Clrvis()) continue;
      others = true;
      for (const auto& [round, p] : points) {
        const auto at = full->second.find(round);
        equal_time =
            equal_time && at != full->second.end() &&
            std::abs(p.human_seconds - at->second.human_seconds) <= 0.05 * at->second.human_seconds;
      }
    }
    auto feedback = [](const ExperimentMethod& m) { return m.takes_feedback(); };
    if (!others || !equal_time || !FirstTime(&seen, RunsOf(e, feedback))) continue;
    any = true;
    r << "\n| " << e.name << ", by human seconds |";
    for (const auto& [round, p] : full->second) r << " " << std::lround(p.human_seconds) << " |";
    r << "\n|---|";
    for (size_t k = 0; k < full->second.size(); ++k) r << "---|";
    r << "\n";
    for (const auto& [method, points] : summary) {
      if (!method.takes_feedback()) continue;
      r << "| " << method.Name() << " |";
      for (const auto& [round, p] : full->second) {
        const auto at = points.find(round);
        r << " " << (at == points.end() ? "-" : PointCell(at->second)) << " |";
      }
      r << "\n";
    }
  }
  return any ? "\n### Every method's mean return, round by round\n\nMean ± s.e. over seeds. The "
               "columns are full CLRVis's human seconds at each round (its variants spend the "
               "same; DRLHP's round spends up to one comparison's seconds less).\n" +
                   r.str()
             : "";
}

// Whether full CLRVis has stopped improving: each seed's return at its last round against the
// round a quarter of its rounds before, paired.
std::string PlateauTable(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  r << "| experiment | rounds | seeds | return at round A | at the last round B | B - A, paired "
       "[95%] | p (rises) | |\n|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  std::vector<Runs> seen;
  for (const ExperimentData& e : experiments) {
    std::map<int, std::map<int, double>> by_seed;  // seed -> round -> return
    int last = -1;
    for (const Row& row : e.rows) {
      if (!(row.method == ExperimentMethod::Clrvis()) || row.round < 0) continue;
      by_seed[row.seed][row.round] = row.oracle_return;
      last = std::max(last, row.round);
    }
    auto clrvis = [](const ExperimentMethod& m) { return m == ExperimentMethod::Clrvis(); };
    if (last < 3 || !FirstTime(&seen, RunsOf(e, clrvis))) continue;
    const int from = last - std::max(1, (last + 1) / 4);
    PairedValues v;
    for (const auto& [seed, rounds] : by_seed) {
      const auto a = rounds.find(from), b = rounds.find(last);
      if (a == rounds.end() || b == rounds.end()) continue;
      v.at.push_back(b->second);
      v.from.push_back(a->second);
    }
    if (v.at.size() < 2) continue;
    any = true;
    const BootstrapInterval change = PairedChange(v);
    const char* verdict = !change.valid     ? "-"
                          : change.low > 0  ? "still rising"
                          : change.high < 0 ? "falling"
                                            : "no significant change";
    r << "| " << e.name << " | " << last + 1 << " | " << v.at.size() << " | A = " << from << ": "
      << MeanSeCell(v.from, "%.3f") << " | B = " << last << ": "
      << PairedCells(v, change, "%.3f", +1) << " | " << verdict << " |\n";
  }
  return any ? "\n### Has CLRVis stopped improving?\n\n"
               "Full CLRVis's return at its last round against a quarter of its rounds before, "
               "seed by seed.\n\n" +
                   r.str()
             : "";
}

// The machine time of each folder's jobs (jobs.csv: reused jobs count with the seconds they
// took where they ran).
std::string TimeTable(const std::vector<ExperimentData>& experiments) {
  using Kind = ExperimentMethod::Kind;
  std::ostringstream r;
  r << "| experiment | jobs | hosts | job seconds in all | a CLRVis job, median s | a DRLHP job, "
       "median s | an oracle job, median s |\n|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const ExperimentData& e : experiments) {
    if (e.job_times.empty()) continue;
    any = true;
    std::map<Kind, std::vector<double>> by_kind;
    std::set<std::string> hosts;
    double all = 0;
    for (const ExperimentData::JobTime& j : e.job_times) {
      by_kind[j.method.kind].push_back(j.seconds);
      hosts.insert(j.host);
      all += j.seconds;
    }
    auto median = [&by_kind](Kind kind) {
      const auto it = by_kind.find(kind);
      return it == by_kind.end() ? std::string("-")
                                 : Format("%.0f", DescribeSample(it->second).median);
    };
    r << "| " << e.name << " | " << e.job_times.size() << " | " << hosts.size() << " | "
      << Format("%.0f", all) << " | " << median(Kind::kClrvis) << " | " << median(Kind::kDrlhp)
      << " | " << median(Kind::kOracle) << " |\n";
  }
  return any ? "\n### Machine time (jobs.csv)\n\n" + r.str() : "";
}

// The builds that made the folders, by their report.md (a human-time folder's build.txt): each
// build with the folders it made, in the folders' order; the folders that name none last.
std::string BuildsTable(const std::vector<ExperimentData>& experiments,
                        const std::vector<HumanTimeData>& human_time) {
  std::vector<std::pair<std::string, std::string>> named;  // folder, its build ("": none)
  for (const ExperimentData& e : experiments) named.emplace_back(e.name, e.made_by.build);
  for (const HumanTimeData& h : human_time) named.emplace_back(h.name, h.build);
  if (named.empty()) return "";
  // build -> its folders, the build first seen first
  std::vector<std::pair<std::string, std::string>> builds;
  std::string unnamed;
  for (const auto& [folder, build] : named) {
    if (build.empty()) {
      unnamed += (unnamed.empty() ? "" : ", ") + folder;
      continue;
    }
    auto it = std::find_if(builds.begin(), builds.end(),
                           [&build = build](const auto& b) { return b.first == build; });
    if (it == builds.end()) it = builds.insert(builds.end(), {build, ""});
    it->second += (it->second.empty() ? "" : ", ") + folder;
  }
  std::ostringstream r;
  r << "### The builds that made these folders\n\n"
       "By each experiment folder's report.md (a human-time folder's build.txt): the build that "
       "made every one of its results (commit and flavour: compiler, flags, instruction sets; "
       "deploy/experiment/job_folder.h). "
    << builds.size() << (builds.size() == 1 ? " build" : " builds") << " named"
    << (unnamed.empty() ? "" : "; some folders name none") << ".\n\n"
    << "| build | folders |\n|---|---|\n";
  for (const auto& [build, folders] : builds) r << "| " << build << " | " << folders << " |\n";
  if (!unnamed.empty()) r << "| (none named) | " << unnamed << " |\n";
  r << "\n";
  return r.str();
}

std::string FinalReturnsTable(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  r << "\n### Every method's final return\n\n"
       "Mean ± s.e. and median over seeds, and each seed's return at its last round, seed by "
       "seed in the order of their numbers.\n\n"
       "| experiment | method | seeds | rounds | human seconds | env steps | final oracle return "
       "(mean ± s.e.) | median | by seed |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const ExperimentData& e : experiments) {
    for (const auto& [method, points] : Summarise(e.rows)) {
      if (points.empty()) continue;
      const Point& last = points.rbegin()->second;
      const bool oracle = !method.takes_feedback();
      const size_t rounds = points.size() - points.count(kBeforeFeedback);
      std::vector<double> finals;
      std::string seeds;
      for (const auto& [seed, last_row] : LastRounds(e.rows, method)) {
        finals.push_back(last_row.oracle_return);
        seeds += (seeds.empty() ? "" : ", ") + Format("%.4g", last_row.oracle_return);
      }
      r << "| " << e.name << " | " << method.Name() << " | " << last.n << " | "
        << (oracle ? "-" : std::to_string(rounds)) << " | "
        << (oracle ? "-" : std::to_string(std::lround(last.human_seconds))) << " | "
        << Format("%.0f", last.env_steps) << " | " << Format("%.3f", last.mean) << " ± "
        << Format("%.3f", last.se) << " | " << Format("%.4g", DescribeSample(finals).median)
        << " | " << seeds << " |\n";
    }
  }
  return r.str();
}

}  // namespace

std::string ResultsTables(const std::vector<ExperimentData>& experiments,
                          const std::vector<HumanTimeData>& human_time) {
  std::string folders, costs;
  for (const HumanTimeData& h : human_time) costs += (costs.empty() ? "" : ", ") + h.name;
  for (const ExperimentData& e : experiments) folders += (folders.empty() ? "" : ", ") + e.name;
  return "Made by `clrvis tables` from " +
         (costs.empty() ? ""
                        : "the table.csv, compare_table.csv and build.txt of " + costs + " and ") +
         "the results.csv (and break_even.csv, maps.csv, jobs.csv, and report.md's build) of " +
         folders +
         "; do not edit by hand. A folder whose runs are an earlier folder's (linked in) is not "
         "repeated in a table. Intervals: 95% percentile bootstrap over seeds (paired: each "
         "seed with both its runs); p: one-sided (a > b).\n\n" +
         ClaimsTable(experiments) + BuildsTable(experiments, human_time) +
         HumanTimeTable(human_time) + H1Table(experiments) + SpeedUpTable(experiments) +
         H2Table(experiments) + AgreementTable(experiments) +
         LabelledComparisons(experiments,
                             "The paper's design choices: CLRVis against each ablation",
                             "the choice helps", AblationComparisons) +
         LabelledComparisons(experiments, "H1 as the simulated human errs", "H1 holds (paired)",
                             NoiseComparisons) +
         BreakEvenTable(experiments) + DrlhpBudgetsTable(experiments) + MRuleTable(experiments) +
         ProgressionTable(experiments) + VariantMapsTable(experiments) +
         RoundMeansTable(experiments) + PlateauTable(experiments) + TimeTable(experiments) +
         FinalReturnsTable(experiments);
}

namespace {

// where the block begins (the first marker's line) and ends (after the second marker)
Status FindBlock(const std::string& readme, size_t* begin, size_t* begin_end, size_t* end) {
  *begin = readme.find(kBegin);
  if (*begin == std::string::npos) {
    return InvalidArgument(std::string("no '") + kBegin + " FOLDER... -->' marker");
  }
  if (readme.find(kBegin, *begin + 1) != std::string::npos) {
    return InvalidArgument(std::string("more than one '") + kBegin + "' marker");
  }
  *begin_end = readme.find("-->", *begin);
  *end = readme.find(kEnd);
  if (*begin_end == std::string::npos || *end == std::string::npos || *end < *begin_end ||
      readme.find(kEnd, *end + 1) != std::string::npos) {
    return InvalidArgument(std::string("expected one '") + kEnd + "' after the '" + kBegin +
                           "' marker");
  }
  *begin_end += 3;
  return Status::Ok();
}

}  // namespace

StatusOr<std::vector<std::string>> TablesFolders(const std::string& readme) {
  size_t begin = 0, begin_end = 0, end = 0;
  CLRVIS_RETURN_IF_ERROR(FindBlock(readme, &begin, &begin_end, &end));
  const size_t from = begin + std::string(kBegin).size();
  std::istringstream words(readme.substr(from, begin_end - 3 - from));
  std::vector<std::string> folders;
  for (std::string w; words >> w;) {
    if (w.find("..") != std::string::npos || w[0] == '/') {
      return InvalidArgument("the folder '" + w + "' is not one beside the README");
    }
    folders.push_back(w);
  }
  if (folders.empty()) return InvalidArgument(std::string("the '") + kBegin + "' names no folder");
  return folders;
}

StatusOr<std::string> ReplaceTablesBlock(const std::string& readme, const std::string& tables) {
  size_t begin = 0, begin_end = 0, end = 0;
  CLRVIS_RETURN_IF_ERROR(FindBlock(readme, &begin, &begin_end, &end));
  return readme.substr(0, begin_end) + "\n\n" + tables + "\n" + readme.substr(end);
}

StatusOr<std::pair<size_t, size_t>> TablesBlockSpan(const std::string& readme) {
  size_t begin = 0, begin_end = 0, end = 0;
  CLRVIS_RETURN_IF_ERROR(FindBlock(readme, &begin, &begin_end, &end));
  return std::make_pair(begin_end, end);
}

}  // namespace clrvis::cli
