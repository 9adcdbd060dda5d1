#include "deploy/experiment_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace clrvis::cli {

bool MethodOrder::operator()(const std::string& a, const std::string& b) const {
  // "name-N" -> (name, N); any other name -> (name, -1)
  auto key = [](const std::string& m) {
    const size_t dash = m.rfind('-');
    const bool numbered = dash != std::string::npos && dash + 1 < m.size() &&
                          m.find_first_not_of("0123456789", dash + 1) == std::string::npos &&
                          m.size() - dash <= 16;
    return numbered ? std::make_pair(m.substr(0, dash), std::stoll(m.substr(dash + 1)))
                    : std::make_pair(m, -1LL);
  };
  const auto ka = key(a), kb = key(b);
  return ka != kb ? ka < kb : a < b;  // drlhp-1000 and drlhp-01000 stay two
}

// per method, per iteration: means over the seeds that have it
Summary Summarise(const std::vector<Row>& rows) {
  std::map<std::string, std::map<int, std::vector<const Row*>>> by;
  for (const Row& r : rows) by[r.method][r.iteration].push_back(&r);
  Summary out;
  for (const auto& [method, iterations] : by) {
    for (const auto& [it, rs] : iterations) {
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
      out[method][it] = p;
    }
  }
  return out;
}

ByMethod<Reach> ReachSeconds(const Summary& summary, double target) {
  ByMethod<Reach> t;
  for (const auto& [method, points] : summary) {
    if (method == "oracle") continue;
    Reach& reach = t[method];
    for (const auto& [it, p] : points) {
      if (p.mean >= target) {
        reach.seconds = p.human_seconds;
        reach.first_round = it == points.begin()->first;
        break;
      }
    }
  }
  return t;
}

std::string Report(const ReportInfo& info, const std::vector<Row>& rows, const Summary& summary) {
  std::ostringstream r;
  char line[512];
  r << "# CLRVis against DRLHP on " << info.env << " (" << info.mode << "-term, " << info.seeds
    << " seeds)\n\n"
    << "Made by `clrvis experiment` (--jobs " << info.jobs << "): its jobs ran for "
    << std::lround(info.job_s) << " s in all (this invocation: " << std::lround(info.wall_s)
    << " s of wall time). "
    << "Mean oracle episode return over seeds (± standard error) after each round.\n\n"
    << "| method | rounds | human seconds | env steps | final oracle return |\n"
    << "|---|---|---|---|---|\n";
  for (const auto& [method, points] : summary) {
    if (points.empty()) continue;
    const Point& last = points.rbegin()->second;
    const std::string rounds = method == "oracle" ? "-" : std::to_string(points.size());
    const std::string human =
        method == "oracle" ? "-" : std::to_string(std::lround(last.human_seconds));
    std::snprintf(line, sizeof(line), "| %s | %s | %s | %.0f | %.3f ± %.3f (n=%d) |\n",
                  method.c_str(), rounds.c_str(), human.c_str(), last.env_steps, last.mean, last.se,
                  last.n);
    r << line;
  }
  auto best_of = [&summary](const std::string& prefix, std::string* best_method) {
    double best = -INFINITY;
    for (const auto& [method, points] : summary) {
      if (method.rfind(prefix, 0) != 0) continue;
      for (const auto& [it, p] : points) {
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
    std::string slow;
    for (const auto& [method, reach] : t) {
      if (method.rfind("drlhp", 0) == 0 && !std::isnan(reach.seconds) &&
          (slow.empty() || reach.seconds < t.at(slow).seconds)) {
        slow = method;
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
      std::snprintf(line, sizeof(line), "| %s | %s |\n", method.c_str(), s.c_str());
      r << line;
    }
    const Reach fast = t.count("clrvis") ? t.at("clrvis") : Reach{};
    const Reach other = t.count(slow) ? t.at(slow) : Reach{};
    if (!std::isnan(fast.seconds) && !std::isnan(other.seconds) && fast.seconds > 0) {
      // a first-round reach is an upper bound on the seconds needed
      const char* bound = fast.first_round && other.first_round ? "~"
                          : fast.first_round                    ? ">= "
                          : other.first_round                   ? "<= "
                                                                : "";
      std::snprintf(line, sizeof(line),
                    "\nSpeed-up in human time (%s / clrvis): %s%.2fx (the paper: 2.5x on Reacher, "
                    "7x on HalfCheetah, long-term).\n",
                    slow.c_str(), bound, other.seconds / fast.seconds);
      r << line;
    }
    return fast.seconds;
  };
  // DRLHP's best mean return over its rounds (every DRLHP variant), and when each method first
  // reaches it; if CLRVis never does (in the long-term figure its run is far shorter in human
  // time than DRLHP's), also when each reaches CLRVis's best: the speed-up at that return
  std::string drlhp_best, clrvis_best;
  const double best = best_of("drlhp", &drlhp_best);
  if (std::isfinite(best)) {
    const double clrvis_reach = reach_table("DRLHP's best mean return (" + drlhp_best + ")", best);
    const double own = best_of("clrvis", &clrvis_best);
    if (std::isnan(clrvis_reach) && std::isfinite(own)) {
      reach_table("CLRVis's best mean return", own);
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
      std::snprintf(line, sizeof(line), "| %s | %.3f | %.3f |\n", method.c_str(), a.all / a.rounds,
                    a.top / a.rounds);
      r << line;
    }
  }
  return r.str();
}

}  // namespace clrvis::cli
