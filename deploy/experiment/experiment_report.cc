#include "deploy/experiment/experiment_report.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <utility>

#include "deploy/experiment/experiment_stats.h"
#include "deploy/experiment/method_comparison.h"

namespace clrvis::cli {

std::map<int, Row> LastRounds(const std::vector<Row>& rows, const ExperimentMethod& method) {
  std::map<int, Row> last;
  for (const Row& r : rows) {
    if (!(r.method == method) || r.round == kBeforeFeedback || !std::isfinite(r.oracle_return)) {
      continue;
    }
    const auto [it, fresh] = last.try_emplace(r.seed, r);
    if (!fresh && r.round > it->second.round) it->second = r;
  }
  return last;
}

// per method, per round: means over the seeds that have it
Summary Summarise(const std::vector<Row>& rows) {
  ByMethod<std::map<int, std::vector<const Row*>>> by;
  for (const Row& r : rows) by[r.method][r.round].push_back(&r);
  Summary out;
  for (const auto& [method, rounds] : by) {
    for (const auto& [round, rs] : rounds) {
      Point p;
      p.n = static_cast<int>(rs.size());
      for (const Row* r : rs) {
        p.human_seconds += r->human_seconds / p.n;
        p.env_steps += r->env_steps / p.n;
        p.mean += r->oracle_return / p.n;
      }
      double var = 0;
      for (const Row* r : rs) var += (r->oracle_return - p.mean) * (r->oracle_return - p.mean);
      p.se = p.n > 1 ? std::sqrt(var / (p.n - 1) / p.n) : 0;
      out[method][round] = p;
    }
  }
  return out;
}

ByMethod<Reach> ReachSeconds(const Summary& summary, double target) {
  ByMethod<Reach> t;
  for (const auto& [method, points] : summary) {
    if (!method.takes_feedback()) continue;
    Reach& reach = t[method];
    for (const auto& [round, p] : points) {
      if (round == kBeforeFeedback) continue;
      if (p.mean >= target) {
        reach.seconds = p.human_seconds;
        reach.first_round = round == 0;
        break;
      }
    }
  }
  return t;
}

double BestMean(const Summary& summary, ExperimentMethod::Kind kind, ExperimentMethod* which) {
  double best = -INFINITY;
  for (const auto& [method, points] : summary) {
    if (method.kind != kind) continue;
    for (const auto& [round, p] : points) {
      if (round == kBeforeFeedback) continue;
      if (p.mean > best) {
        best = p.mean;
        *which = method;
      }
    }
  }
  return best;
}

SpeedUp SpeedUpAt(const Summary& summary, double target) {
  using Kind = ExperimentMethod::Kind;
  SpeedUp s;
  s.target = target;
  s.reach = ReachSeconds(summary, target);
  bool have_drlhp = false;
  for (const auto& [method, reach] : s.reach) {
    if (method.kind == Kind::kDrlhp && !std::isnan(reach.seconds) &&
        (!have_drlhp || reach.seconds < s.reach.at(s.drlhp).seconds)) {
      s.drlhp = method;
      have_drlhp = true;
    }
  }
  const ExperimentMethod clrvis = ExperimentMethod::Clrvis();
  if (s.reach.count(clrvis)) s.clrvis = s.reach.at(clrvis);
  if (have_drlhp) s.other = s.reach.at(s.drlhp);
  if (std::isnan(s.clrvis.seconds) || std::isnan(s.other.seconds) || !(s.clrvis.seconds > 0)) {
    return s;
  }
  // a first-round reach is an upper bound on the seconds needed
  s.bound = s.clrvis.first_round && s.other.first_round ? "~"
            : s.clrvis.first_round                      ? ">= "
            : s.other.first_round                       ? "<= "
                                                        : "";
  s.ratio = s.other.seconds / s.clrvis.seconds;
  s.valid = true;
  return s;
}

namespace {

// "CLRVis against DRLHP at equal human time": the two methods' final returns and every
// statistic of the comparison, and H1
std::string EqualTimeStatistics(const std::vector<Row>& rows) {
  const MethodComparison c =
      CompareAtEqualTime(rows, ExperimentMethod::Clrvis(), ExperimentMethod::Drlhp());
  if (!c.comparable()) return "";
  std::ostringstream r;
  char line[512];
  r << "\n## Statistics: CLRVis against DRLHP at equal human time\n\n"
    << "Final return (round " << c.grid.back() << ") over seeds.\n\n"
    << "| method | seeds | mean ± s.e. | median |\n|---|---|---|---|\n";
  for (int m = 0; m < 2; ++m) {
    const Describe d = DescribeSample(c.finals[m]);
    std::snprintf(line, sizeof(line), "| %s | %d | %.3f ± %.3f | %.3f |\n",
                  (m == 0 ? c.a : c.b).Name().c_str(), d.n, d.mean, d.se, d.median);
    r << line;
  }
  if (c.diff.valid) {
    std::snprintf(line, sizeof(line),
                  "\nMean over the %zu rounds of the equal-human-time grid of (CLRVis - DRLHP) "
                  "mean return: %.3f, 95%% bootstrap interval [%.3f, %.3f] (%d resamples of "
                  "each method's seeds).\n",
                  c.grid.size(), c.diff.estimate, c.diff.low, c.diff.high, c.diff.resamples);
    r << line;
  }
  if (c.welch.valid) {
    std::snprintf(line, sizeof(line),
                  "Welch's one-sided t-test of the final returns (CLRVis > DRLHP): t = %.3f, "
                  "df = %.1f, p = %.4f.\n",
                  c.welch.t, c.welch.df, c.welch.p_greater);
    r << line;
  }
  if (c.paired_diff.valid && c.paired.valid) {
    std::snprintf(line, sizeof(line),
                  "Paired by seed (a seed's two runs share their env seed and initial policy; "
                  "%zu seeds): the same mean difference %.3f, 95%% bootstrap interval [%.3f, "
                  "%.3f] (%d resamples of the seeds, each with both its runs); the paired "
                  "one-sided t-test of the final returns: t = %.3f, df = %.0f, p = %.4f.\n",
                  c.paired_seeds, c.paired_diff.estimate, c.paired_diff.low, c.paired_diff.high,
                  c.paired_diff.resamples, c.paired.t, c.paired.df, c.paired.p_greater);
    r << line;
  }
  if (c.effect.valid) {
    std::snprintf(line, sizeof(line),
                  "Effect size of the final returns: Cohen's d = %.2f, 95%% bootstrap interval "
                  "[%.2f, %.2f] (0.2 small, 0.5 medium, 0.8 large).\n",
                  c.effect.estimate, c.effect.low, c.effect.high);
    r << line;
  }
  if (c.diff.valid && c.welch.valid) {
    r << "\n**H1 (CLRVis recovers better rewards than DRLHP with the same labeling time) "
      << (c.holds() ? "holds" : "does not hold")
      << " at 95%** (it holds when the interval lies above 0 and p < 0.05).";
    if (c.paired_diff.valid && c.paired.valid) {
      r << " Paired by seed it " << (c.paired_holds() ? "holds" : "does not hold") << ".";
    }
    r << "\n";
  } else {
    r << "\nToo few seeds for the interval and the test (2 a method at least).\n";
  }
  return r.str();
}

// The ablations: full CLRVis against each of its variants without a design choice
std::string AblationSection(const std::vector<Row>& rows, const Summary& summary) {
  const std::vector<MethodComparison> comparisons = AblationComparisons(rows, summary);
  if (comparisons.empty()) return "";
  return "\n## The paper's design choices: CLRVis against each ablation at equal human time\n\n"
         "clrvis-nomix: the map's states from the current policy alone; clrvis-contrastive: the "
         "map from the image encoder alone; clrvis-reward: from the reward model's embedding "
         "alone (docs/experiment.md). The same rounds, so the same human seconds. A choice "
         "helps when full CLRVis is better paired by seed (interval above 0, p < 0.05).\n\n" +
         ComparisonTable(comparisons, "the choice helps");
}

// The noise sweep: each noise level's CLRVis against DRLHP (H1 as the labeler errs)
std::string NoiseSection(const std::vector<Row>& rows, const Summary& summary) {
  const std::vector<MethodComparison> comparisons = NoiseComparisons(rows, summary);
  if (comparisons.empty()) return "";
  return "\n## H1 as the simulated human errs: each noise level against DRLHP at equal human "
         "time\n\nclrvis-nP: the simulated human's noise at P percent (the experiment's "
         "--noise-kind; docs/experiment.md); DRLHP's teacher stays noise-free.\n\n" +
         ComparisonTable(comparisons, "H1 holds (paired)");
}

// Report's first paragraph, which ParseReportProvenance reads back
constexpr const char* kMadeByPlan = "Made by `clrvis experiment` from plan `";
constexpr const char* kMadeWith = " with ";
constexpr const char* kMadeByEnd = " (where and how long each job ran: jobs.csv). ";

}  // namespace

std::string Report(const ReportInfo& info, const std::vector<Row>& rows, const Summary& summary) {
  std::ostringstream r;
  char line[512];
  r << "# CLRVis against DRLHP on " << info.env << " (" << ExperimentModeTitle(info.mode) << ", "
    << info.seeds << " seeds)\n\n"
    << kMadeByPlan << info.plan_digest.substr(0, 12) << "`"
    << (info.build.empty() ? "" : kMadeWith + info.build) << kMadeByEnd
    << "Mean oracle episode return over seeds (± standard error) after each round.\n\n"
    << "| method | rounds | human seconds | env steps | final oracle return |\n"
    << "|---|---|---|---|---|\n";
  for (const auto& [method, points] : summary) {
    if (points.empty()) continue;
    const Point& last = points.rbegin()->second;
    const bool oracle = !method.takes_feedback();
    const size_t feedback_rounds = points.size() - points.count(kBeforeFeedback);
    const std::string rounds = oracle ? "-" : std::to_string(feedback_rounds);
    const std::string human = oracle ? "-" : std::to_string(std::lround(last.human_seconds));
    std::snprintf(line, sizeof(line), "| %s | %s | %s | %.0f | %.3f ± %.3f (n=%d) |\n",
                  method.Name().c_str(), rounds.c_str(), human.c_str(), last.env_steps, last.mean,
                  last.se, last.n);
    r << line;
  }
  // a table of when each method reaches `target`, and the speed-up of CLRVis over the DRLHP
  // variant that gets there first
  auto reach_table = [&](const std::string& title, double target) {
    const SpeedUp s = SpeedUpAt(summary, target);
    std::snprintf(line, sizeof(line),
                  "\n%s: %.4g.\n\n| method | human seconds to reach it |\n|---|---|\n",
                  title.c_str(), target);
    r << line;
    for (const auto& [method, reach] : s.reach) {
      std::string text = "never";
      if (!std::isnan(reach.seconds)) {
        text = std::to_string(std::lround(reach.seconds));
        if (reach.first_round) text = "<= " + text + " (its first round)";
      }
      std::snprintf(line, sizeof(line), "| %s | %s |\n", method.Name().c_str(), text.c_str());
      r << line;
    }
    if (s.valid) {
      std::snprintf(line, sizeof(line),
                    "\nSpeed-up in human time (%s / clrvis): %s%.2fx (the paper: 2.5x on Reacher, "
                    "7x on HalfCheetah, long-term).\n",
                    s.drlhp.Name().c_str(), s.bound.c_str(), s.ratio);
      r << line;
    }
    return s.clrvis.seconds;
  };
  // DRLHP's best mean return over its rounds (every DRLHP variant), and when each method first
  // reaches it; if CLRVis never does (in the long-term figure its run is far shorter in human
  // time than DRLHP's), also when each reaches CLRVis's best: the speed-up at that return
  using Kind = ExperimentMethod::Kind;
  ExperimentMethod drlhp_best, clrvis_best;
  const double best = BestMean(summary, Kind::kDrlhp, &drlhp_best);
  if (std::isfinite(best)) {
    const double clrvis_reach =
        reach_table("DRLHP's best mean return (" + drlhp_best.Name() + ")", best);
    const double own = BestMean(summary, Kind::kClrvis, &clrvis_best);
    if (std::isnan(clrvis_reach) && std::isfinite(own)) {
      reach_table("CLRVis's best mean return", own);
    }
  }
  if (info.mode == ExperimentMode::kShort || info.mode == ExperimentMode::kAblation) {
    r << EqualTimeStatistics(rows);
  }
  if (info.mode == ExperimentMode::kAblation) r << AblationSection(rows, summary);
  if (info.mode == ExperimentMode::kNoise) r << NoiseSection(rows, summary);
  if (!info.map_gaps.empty()) {
    r << "\nThe maps CLRVis's labeler saw (" << info.map_method
      << "'s; maps.csv has every CLRVis method's, seed by seed): the neighbour reward gap (the "
         "mean |oracle reward difference| between a state and its 10 nearest states on the map) "
         "over the same "
         "mean for all pairs of the round's states; 0: neighbours share their reward, about 1: "
         "no better than a random layout (embedder/map_quality.h). The t-SNE progression "
         "figure shows the first seed's.\n\n"
         "| round | gap ratio (mean over seeds) | neighbour gap | seeds | first seed's ratio |\n"
         "|---|---|---|---|---|\n";
    for (const auto& [round, g] : info.map_gaps) {
      std::snprintf(line, sizeof(line), "| %d | %.3f | %.4g | %d | %.3f |\n", round, g.ratio,
                    g.neighbours, g.seeds, g.first_seed_ratio);
      r << line;
    }
  }
  // how well each method's reward model orders the states the next round brings
  struct AgreementSum {
    double all = 0, top = 0;
    int rounds = 0;
  };
  ByMethod<AgreementSum> agreement;
  for (const Row& row : rows) {
    if (std::isnan(row.heldout_agreement) || std::isnan(row.heldout_agreement_top)) continue;
    AgreementSum& a = agreement[row.method];
    a.all += row.heldout_agreement;
    a.top += row.heldout_agreement_top;
    ++a.rounds;
  }
  if (!agreement.empty()) {
    r << "\nThe reward model's agreement with the oracle: the fraction of pairs of a round's "
         "states it orders as the oracle reward does, measured before it is refitted on the "
         "round (states it has not been trained on), mean over rounds 1.. and seeds; 0.5 is "
         "chance.\n\n| method | all pairs | pairs in the top quarter by oracle reward |\n"
         "|---|---|---|\n";
    for (const auto& [method, a] : agreement) {
      std::snprintf(line, sizeof(line), "| %s | %.3f | %.3f |\n", method.Name().c_str(),
                    a.all / a.rounds, a.top / a.rounds);
      r << line;
    }
  }
  return r.str();
}

ReportProvenance ParseReportProvenance(const std::string& report) {
  ReportProvenance p;
  const size_t at = report.find(kMadeByPlan);
  if (at == std::string::npos) return p;
  const size_t plan = at + std::strlen(kMadeByPlan);
  const size_t tick = report.find('`', plan);
  const size_t end = report.find(kMadeByEnd, plan);
  const size_t line = report.find('\n', plan);
  if (tick == std::string::npos || end == std::string::npos || end > line || tick > end) return p;
  const std::string with = report.substr(tick + 1, end - tick - 1);
  if (!with.empty() && with.rfind(kMadeWith, 0) != 0) return p;
  p.plan = report.substr(plan, tick - plan);
  if (!with.empty()) p.build = with.substr(std::strlen(kMadeWith));
  return p;
}

}  // namespace clrvis::cli
