// The plan of `clrvis experiment`: which jobs it runs and what each runs. For each seed
// s = 0..seeds-1 (added to env.seed):
//   clrvis-sS   a full CLRVis run (`clrvis run`, the simulated human), for clrvis_rounds rounds
//               if given (the paper's long-term figure runs CLRVis longer than DRLHP);
//   drlhp-sS    the same run with the DRLHP labeler (oracle comparisons, 3 s each) at CLRVis's
//               seconds per round (short mode), or drlhp-N-sS, one per total N of comparisons
//               over the run on DRLHP's schedule (long mode); its reward model trained as
//               drlhp_training says (the paper's DRLHP table by default);
//   oracle-sS   PPO on the oracle reward for the config's env steps (`clrvis oracle`).
// The break-even mode sweeps both methods' feedback instead (deploy/experiment/break_even.h):
//   clrvis-mM-sS  CLRVis with the simulated human ranking M clusters a map, charged the
//                 modelled seconds of an M-ranking when given (results/human_time/);
//   drlhp-rB-sS   DRLHP with B comparisons every round (equal_time at B * 3 s a round);
// and no oracle jobs. The ablation mode runs, beside clrvis-sS and drlhp-sS of the short mode,
// CLRVis with one of the paper's design choices taken out (same rounds, so the same human time):
//   clrvis-nomix-sS        the map's states from the current policy alone (no mixed policy);
//   clrvis-contrastive-sS  the map from the image encoder alone (no reward embedding);
//   clrvis-reward-sS       the map from the reward model's embedding alone;
// the noise mode CLRVis with a simulated human who errs at each of --noise-levels P percent:
//   clrvis-nP-sS           labeler.simulated_human.noise swap and/or mix (--noise-kind) P / 100;
// neither runs the oracle.
// Each job has its folder OUT/jobs/NAME/ with its config.yaml (the experiment's config with
// the job's seed and labeler), job.log, run/ and, once it finished, DONE. A finished job is
// reused only if its config is the one this plan would write.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "deploy/experiment/experiment_method.h"
#include "deploy/experiment/experiment_mode.h"
#include "deploy/run/run_config.h"

namespace clrvis::cli {

struct ExperimentPlanOptions {
  std::string config;  // the run config every job starts from
  std::string out;     // the experiment's folder
  ExperimentMode mode = ExperimentMode::kShort;
  int seeds = 5;
  int first_seed = 0;  // the seeds are first_seed .. first_seed + seeds - 1 (held-out ones: 100..)
  std::vector<int64_t> drlhp_totals = {1000, 3000, 10000};  // long mode
  int clrvis_rounds = 0;                                    // 0: the config's learner.rounds
  std::vector<int> ranked_clusters = {4, 6, 8, 12, 16};     // break-even: CLRVis's M
  std::vector<int> drlhp_per_round = {10, 30, 100};         // break-even: DRLHP's budgets
  // break-even: the seconds an M-ranking is charged, by M (from `clrvis human-time`'s
  // table); an M not in it is charged the config's seconds_per_ranking
  std::map<int, double> ranking_seconds;
  // noise: the simulated human's error rates in percent (0: the short mode's clrvis), and
  // which noise they set: "swap" (neighbouring ranked clusters swapped with that probability),
  // "mix" (that share of each ranked cluster's states from its neighbour) or "both"
  std::vector<int> noise_percent = {0, 10, 20, 30};
  std::string noise_kind = "both";
  bool oracle = true;  // the oracle PPO jobs (short and long modes)
  // how DRLHP's reward model is trained: "paper" (its Table 1: 200 initial epochs over its
  // comparisons, 2 a round, batch 50, lr 3e-4; the initial model on states of a random policy,
  // as the appendix says) or "clrvis" (the config's reward_model and round-0 states, CLRVis's
  // Table 2 settings: the comparison before issue 18)
  std::string drlhp_training = "paper";
  // DRLHP at its strongest (docs/experiment.md): "uniform" pairs (the paper's baseline) or
  // "disagreement" (Christiano et al.: the most disputed of 10x as many pairs by an ensemble
  // of kDrlhpEnsemble reward models, each on a bootstrap of the comparisons); and the epochs of
  // each later fit (0: the training's, the paper's 2)
  std::string drlhp_selection = "uniform";
  int drlhp_epochs_per_round = 0;
  // the seconds a DRLHP comparison is charged (and budgeted at equal time): 0, the config's
  // labeler.drlhp.seconds_per_comparison (the paper's 3 s); or the human-time model's
  // (`clrvis human-time --compare`), to charge both methods by one model
  double comparison_seconds = 0;
};

constexpr int kDrlhpEnsemble = 3;  // Christiano et al. (2017)

struct JobSpec {
  std::string name;  // "clrvis-s0", "drlhp-3000-s2", "oracle-s1"
  ExperimentMethod method;
  int seed = 0;    // added to env.seed
  int rounds = 0;  // of its run (the oracle's: the config's, for its steps)
  std::string dir;
  std::string run_dir() const { return dir + "/run"; }
  bool finished() const;  // DONE exists
};

// The seconds a DRLHP comparison of the plan is charged: --comparison-seconds or the config's.
double SecondsPerComparison(const ExperimentPlanOptions& options, const RunConfig& base);

// Whether the plan has oracle PPO jobs (short and long mode, unless --no-oracle).
bool RunsOracle(const ExperimentPlanOptions& options);

// The jobs, seed by seed, in method order.
std::vector<JobSpec> PlanJobs(const ExperimentPlanOptions& options, const RunConfig& base);

// Writes the job's config.yaml (it must load as a run config). Not for oracle jobs, which run
// the experiment's config itself.
Status WriteJobConfig(const ExperimentPlanOptions& options, const RunConfig& base,
                      const JobSpec& job);
// OK when the finished job's config.yaml reads as the one WriteJobConfig would write now (the
// same keys, each value the same text or the same number); else an error that names the job
// and what to do.
Status CheckFinishedJob(const ExperimentPlanOptions& options, const RunConfig& base,
                        const JobSpec& job);

// The command that runs (or, from its checkpoint, resumes) the job, and whether its run folder
// must be emptied first (a job that never checkpointed starts over). An oracle job checkpoints
// every kOracleSaveEvery updates.
constexpr int kOracleSaveEvery = 100;
struct JobCommand {
  std::vector<std::string> argv;
  bool fresh = true;
};
JobCommand CommandOf(const ExperimentPlanOptions& options, const RunConfig& base,
                     const JobSpec& job, const std::string& clrvis);

}  // namespace clrvis::cli
