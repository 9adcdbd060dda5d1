#include "deploy/experiment/experiment_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "deploy/experiment/experiment_stats.h"

namespace clrvis::cli {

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

namespace {

// CLRVis against DRLHP in the short-term (equal-human-time) figure: per seed, the return at
// each round both methods reached in every seed (round k of both is the same human seconds)
std::string EqualTimeStatistics(const std::vector<Row>& rows) {
  const ExperimentMethod clrvis = ExperimentMethod::Clrvis(), drlhp = ExperimentMethod::Drlhp();
  std::map<int, std::map<int, double>> by_seed[2];  // method -> seed -> round -> return
  for (const Row& row : rows) {
    if (std::isnan(row.oracle_return)) continue;
    if (row.method == clrvis) by_seed[0][row.seed][row.round] = row.oracle_return;
    if (row.method == drlhp) by_seed[1][row.seed][row.round] = row.oracle_return;
  }
  if (by_seed[0].empty() || by_seed[1].empty()) return "";
  // the rounds every seed of both has
  std::vector<int> grid;
  for (const auto& [round, value] : by_seed[0].begin()->second) {
    if (round == kBeforeFeedback) continue;  // shared by both: no difference to test
    bool everywhere = true;
    for (const auto& method : by_seed) {
      for (const auto& [seed, rounds] : method) everywhere = everywhere && rounds.count(round);
    }
    if (everywhere) grid.push_back(round);
  }
  if (grid.empty()) return "";
  std::vector<std::vector<double>> runs[2];
  std::vector<double> finals[2];
  for (int m = 0; m < 2; ++m) {
    for (const auto& [seed, rounds] : by_seed[m]) {
      std::vector<double> run;
      for (int round : grid) run.push_back(rounds.at(round));
      finals[m].push_back(run.back());
      runs[m].push_back(std::move(run));
    }
  }
  std::ostringstream r;
  char line[512];
  r << "\n## Statistics: CLRVis against DRLHP at equal human time\n\n"
    << "Final return (round " << grid.back() << ") over seeds.\n\n"
    << "| method | seeds | mean ± s.e. | median |\n|---|---|---|---|\n";
  for (int m = 0; m < 2; ++m) {
    const Describe d = DescribeSample(finals[m]);
    std::snprintf(line, sizeof(line), "| %s | %d | %.3f ± %.3f | %.3f |\n",
                  (m == 0 ? clrvis : drlhp).Name().c_str(), d.n, d.mean, d.se, d.median);
    r << line;
  }
  const BootstrapInterval diff = BootstrapMeanDifference(runs[0], runs[1]);
  const TTest welch = WelchTest(finals[0], finals[1]);
  // paired by seed: the seeds both methods ran
  std::vector<std::vector<double>> paired_runs[2];
  std::vector<double> paired_finals[2];
  for (const auto& [seed, rounds] : by_seed[0]) {
    if (by_seed[1].count(seed) == 0) continue;
    for (int m = 0; m < 2; ++m) {
      std::vector<double> run;
      for (int round : grid) run.push_back(by_seed[m].at(seed).at(round));
      paired_finals[m].push_back(run.back());
      paired_runs[m].push_back(std::move(run));
    }
  }
  const BootstrapInterval paired_diff =
      PairedBootstrapMeanDifference(paired_runs[0], paired_runs[1]);
  const TTest paired = PairedTTest(paired_finals[0], paired_finals[1]);
  if (diff.valid) {
    std::snprintf(line, sizeof(line),
                  "\nMean over the %zu rounds of the equal-human-time grid of (CLRVis - DRLHP) "
                  "mean return: %.3f, 95%% bootstrap interval [%.3f, %.3f] (%d resamples of "
                  "each method's seeds).\n",
                  grid.size(), diff.estimate, diff.low, diff.high, diff.resamples);
    r << line;
  }
  if (welch.valid) {
    std::snprintf(line, sizeof(line),
                  "Welch's one-sided t-test of the final returns (CLRVis > DRLHP): t = %.3f, "
                  "df = %.1f, p = %.4f.\n",
                  welch.t, welch.df, welch.p_greater);
    r << line;
  }
  if (paired_diff.valid && paired.valid) {
    std::snprintf(line, sizeof(line),
                  "Paired by seed (a seed's two runs share their env seed and initial policy; "
                  "%zu seeds): the same mean difference %.3f, 95%% bootstrap interval [%.3f, "
                  "%.3f] (%d resamples of the seeds, each with both its runs); the paired "
                  "one-sided t-test of the final returns: t = %.3f, df = %.0f, p = %.4f.\n",
                  paired_finals[0].size(), paired_diff.estimate, paired_diff.low, paired_diff.high,
                  paired_diff.resamples, paired.t, paired.df, paired.p_greater);
    r << line;
  }
  if (diff.valid && welch.valid) {
    const bool holds = diff.low > 0 && welch.p_greater < 0.05;
    r << "\n**H1 (CLRVis recovers better rewards than DRLHP with the same labeling time) "
      << (holds ? "holds" : "does not hold")
      << " at 95%** (it holds when the interval lies above 0 and p < 0.05).";
    if (paired_diff.valid && paired.valid) {
      const bool paired_holds = paired_diff.low > 0 && paired.p_greater < 0.05;
      r << " Paired by seed it " << (paired_holds ? "holds" : "does not hold") << ".";
    }
    r << "\n";
  } else {
    r << "\nToo few seeds for the interval and the test (2 a method at least).\n";
  }
  return r.str();
}

}  // namespace

std::string Report(const ReportInfo& info, const std::vector<Row>& rows, const Summary& summary) {
  std::ostringstream r;
  char line[512];
  const std::string kind = info.mode == "break-even" ? "break-even sweep" : info.mode + "-term";
  r << "# CLRVis against DRLHP on " << info.env << " (" << kind << ", " << info.seeds
    << " seeds)\n\n"
    << "Made by `clrvis experiment` from plan `" << info.plan_digest.substr(0, 12)
    << "` (where and how long each job ran: jobs.csv). "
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
  using Kind = ExperimentMethod::Kind;
  auto best_of = [&summary](Kind wanted, ExperimentMethod* best_method) {
    double best = -INFINITY;
    for (const auto& [method, points] : summary) {
      if (method.kind != wanted) continue;
      for (const auto& [round, p] : points) {
        if (round == kBeforeFeedback) continue;
        if (p.mean > best) {
          best = p.mean;
          *best_method = method;
        }
      }
    }
    return best;
  };
  // a table of when each method reaches `target`, and the speed-up of CLRVis over the DRLHP
  // variant that gets there first
  auto reach_table = [&](const std::string& title, double target) {
    const ByMethod<Reach> t = ReachSeconds(summary, target);
    bool have_slow = false;
    ExperimentMethod slow = ExperimentMethod::Drlhp();
    for (const auto& [method, reach] : t) {
      if (method.kind == Kind::kDrlhp && !std::isnan(reach.seconds) &&
          (!have_slow || reach.seconds < t.at(slow).seconds)) {
        slow = method;
        have_slow = true;
      }
    }
    std::snprintf(line, sizeof(line),
                  "\n%s: %.4g.\n\n| method | human seconds to reach it |\n|---|---|\n",
                  title.c_str(), target);
    r << line;
    for (const auto& [method, reach] : t) {
      std::string s = "never";
      if (!std::isnan(reach.seconds)) {
        s = std::to_string(std::lround(reach.seconds));
        if (reach.first_round) s = "<= " + s + " (its first round)";
      }
      std::snprintf(line, sizeof(line), "| %s | %s |\n", method.Name().c_str(), s.c_str());
      r << line;
    }
    const ExperimentMethod clrvis = ExperimentMethod::Clrvis();
    const Reach fast = t.count(clrvis) ? t.at(clrvis) : Reach{};
    const Reach other = have_slow ? t.at(slow) : Reach{};
    if (!std::isnan(fast.seconds) && !std::isnan(other.seconds) && fast.seconds > 0) {
      // a first-round reach is an upper bound on the seconds needed
      const char* bound = fast.first_round && other.first_round ? "~"
                          : fast.first_round                    ? ">= "
                          : other.first_round                   ? "<= "
                                                                : "";
      std::snprintf(line, sizeof(line),
                    "\nSpeed-up in human time (%s / clrvis): %s%.2fx (the paper: 2.5x on Reacher, "
                    "7x on HalfCheetah, long-term).\n",
                    slow.Name().c_str(), bound, other.seconds / fast.seconds);
      r << line;
    }
    return fast.seconds;
  };
  // DRLHP's best mean return over its rounds (every DRLHP variant), and when each method first
  // reaches it; if CLRVis never does (in the long-term figure its run is far shorter in human
  // time than DRLHP's), also when each reaches CLRVis's best: the speed-up at that return
  ExperimentMethod drlhp_best, clrvis_best;
  const double best = best_of(Kind::kDrlhp, &drlhp_best);
  if (std::isfinite(best)) {
    const double clrvis_reach =
        reach_table("DRLHP's best mean return (" + drlhp_best.Name() + ")", best);
    const double own = best_of(Kind::kClrvis, &clrvis_best);
    if (std::isnan(clrvis_reach) && std::isfinite(own)) {
      reach_table("CLRVis's best mean return", own);
    }
  }
  if (info.mode == "short") r << EqualTimeStatistics(rows);
  if (!info.map_gaps.empty()) {
    r << "\nThe maps CLRVis's labeler saw: the neighbour reward gap (the mean |oracle reward "
         "difference| between a state and its 10 nearest states on the map) over the same "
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

}  // namespace clrvis::cli
