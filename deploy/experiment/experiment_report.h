// What `clrvis experiment` reads off its runs: the tidy rows (one per job and round), their
// means over seeds, and the Markdown report with the human seconds each method needs to reach
// DRLHP's best mean return (and, when CLRVis never gets there, CLRVis's best) and the speed-up.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "deploy/experiment/experiment_method.h"
#include "deploy/experiment/experiment_mode.h"

namespace clrvis::cli {

// The round of a feedback method's row at x = 0: the return of its initial policy, before any
// feedback changed it (the first rollout's episodes; the same for every method of a seed)
constexpr int kBeforeFeedback = -1;

struct Row {
  ExperimentMethod method;
  int seed = 0, round = 0;  // round kBeforeFeedback: the initial policy
  double human_seconds = 0, env_steps = 0, oracle_return = NAN;
  // the reward model's agreement with the oracle on the round's states before it is refitted
  // (learner metrics.csv; NaN for the oracle, round 0 and runs without the columns)
  double heldout_agreement = NAN, heldout_agreement_top = NAN;
};

struct Point {
  double human_seconds = 0, env_steps = 0, mean = 0, se = 0;
  int n = 0;
};

// in the methods' order: clrvis, drlhp, drlhp-1000 before drlhp-3000, oracle
template <typename T>
using ByMethod = std::map<ExperimentMethod, T>;

// method -> round -> the mean over the seeds that have it
using Summary = ByMethod<std::map<int, Point>>;

Summary Summarise(const std::vector<Row>& rows);

// seed -> the row of `method`'s last round (the initial policy's and rows without a finite
// return left out): each seed's final return
std::map<int, Row> LastRounds(const std::vector<Row>& rows, const ExperimentMethod& method);

// When a method's mean return first reaches a target: the human seconds (NaN: never), and
// whether that is its first round, when all that is known is that it took at most that long.
struct Reach {
  double seconds = NAN;
  bool first_round = false;
};
// per method but the oracle
ByMethod<Reach> ReachSeconds(const Summary& summary, double target);

// The best mean return of any method of `kind` at any round after the first feedback (-inf:
// none) and, in *which, the method that has it.
double BestMean(const Summary& summary, ExperimentMethod::Kind kind, ExperimentMethod* which);

// The speed-up in human time at a target return: the seconds CLRVis first reaches it against
// those of the DRLHP variant that reaches it first.
struct SpeedUp {
  double target = NAN;
  ByMethod<Reach> reach;   // every feedback method's
  ExperimentMethod drlhp;  // the DRLHP variant that reaches it first
  Reach clrvis, other;     // CLRVis's reach, that DRLHP variant's
  bool valid = false;      // both reach it
  std::string bound;       // "~" (both at their first round), ">= ", "<= " or ""
  double ratio = NAN;      // other / clrvis seconds
};
SpeedUp SpeedUpAt(const Summary& summary, double target);

// The CLRVis maps' neighbour reward gap at a round (embedder/map_quality.h), over the seeds
// whose map of that round was read; first_seed: the seed the t-SNE progression shows
struct MapGapPoint {
  double ratio = 0, neighbours = 0;  // means over the seeds
  double first_seed_ratio = NAN;
  int seeds = 0;
};

struct ReportInfo {
  std::string env;
  ExperimentMode mode = ExperimentMode::kShort;
  int seeds = 0;
  std::string plan_digest;  // the experiment's plan (deploy/experiment/plan_record.h)
  std::string build;        // the build that made every job's results (JobBuild::ResultsName)
  std::string map_method;   // the CLRVis method of the map table ("clrvis")
  std::map<int, MapGapPoint> map_gaps;  // its maps by round; empty: no table
};

// The Markdown report: final returns, the speed-up tables and the reward model's agreement.
std::string Report(const ReportInfo& info, const std::vector<Row>& rows, const Summary& summary);

// What made a report, read back from its first paragraph as Report writes it: the plan's digest
// (its first 12 hex digits) and ReportInfo::build; both empty for a report that names neither
// (one written before they were, or not by Report)
struct ReportProvenance {
  std::string plan, build;
};
ReportProvenance ParseReportProvenance(const std::string& report);

}  // namespace clrvis::cli
