// `clrvis experiment CONFIG [--seeds N] [--jobs J] [--out DIR] [--mode MODE] [...]`: the
// paper's comparison on one environment: the jobs of deploy/experiment/experiment_plan.h (CLRVis,
// DRLHP and the oracle's PPO per seed), run J at a time on this machine by
// deploy/experiment/job_scheduler.h, resumable (the same command after an interruption goes on; a
// finished job whose config differs from what the command now asks for is refused), then the
// outputs (deploy/cli/experiment_outputs.h: results, report, figures).
//
// On a cluster (docs/experiment.md): `--plan FILE` only plans: the folder records the plan
// (deploy/experiment/plan_record.h) and FILE gets one shell line per job, `clrvis experiment
// --from OUT --plan-id ID --job NAME`, which GNU parallel or a Slurm job array runs on any host
// that shares the folder (deploy/experiment/job_runner.h); `--from OUT --collect` then writes the
// outputs a one-machine invocation would, byte for byte. This machine's scheduler runs the same
// lines.
#include <csignal>
#include <cstdio>
#include <fstream>
#include <set>

#include "core/child_process.h"
#include "core/files.h"
#include "deploy/cli/cli.h"
#include "deploy/cli/experiment_outputs.h"
#include "deploy/experiment/break_even.h"
#include "deploy/experiment/experiment_plan.h"
#include "deploy/experiment/job_folder.h"
#include "deploy/experiment/job_runner.h"
#include "deploy/experiment/job_scheduler.h"
#include "deploy/experiment/plan_record.h"
#include "deploy/run/run_config.h"

namespace clrvis::cli {
namespace {

std::atomic<bool> experiment_interrupted{false};
void OnExperimentSignal(int) { experiment_interrupted.store(true); }

struct ExperimentArgs {
  ExperimentPlanOptions plan;
  std::string mode = "short";
  int jobs = 1;
  bool no_oracle = false, no_figures = false;
  std::string human_time;  // break-even: `clrvis human-time`'s table.csv
  double status_every_s = 10;
  std::string plan_file;  // --plan: write the plan's lines here, run nothing
  std::string from;       // --from OUT: the experiment planned in OUT
  std::string job;        // --job NAME (with --from): run that job here
  std::string plan_id;    // --plan-id (with --job): the plan the line belongs to
  bool collect = false;   // --collect: the outputs from the finished jobs, run nothing
};

// An experiment: what it runs and the record of its plan.
struct Experiment {
  ExperimentPlanOptions plan;
  RunConfig base;
  std::vector<JobSpec> jobs;
  PlanRecord record;
};

StatusOr<Experiment> FromCommandLine(const ExperimentArgs& args) {
  Experiment e;
  e.plan = args.plan;
  e.plan.mode = ExperimentModeOf(args.mode).value_or(ExperimentMode::kShort);  // CLI11 checks it
  e.plan.oracle = !args.no_oracle;
  if (e.plan.drlhp_epochs_per_round > 0 && e.plan.drlhp_training != "paper") {
    return InvalidArgument(
        "--drlhp-epochs-per-round sets the paper's DRLHP training (--drlhp-training paper); "
        "with --drlhp-training clrvis the config's reward_model says how long a fit is");
  }
  CLRVIS_ASSIGN_OR_RETURN(e.base, LoadRunConfig(e.plan.config));
  if (e.plan.mode == ExperimentMode::kBreakEven && !args.human_time.empty()) {
    CLRVIS_ASSIGN_OR_RETURN(e.plan.ranking_seconds,
                            ReadRankingSeconds(args.human_time, e.base.env.name));
  }
  if (e.plan.out.empty()) e.plan.out = "runs/experiment-" + e.base.env.name + "-" + args.mode;
  CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(e.plan.config, 16 << 20));
  e.jobs = PlanJobs(e.plan, e.base);
  e.record = MakePlanRecord(e.plan, text, e.base, e.jobs, SelfExecutable());
  return e;
}

// The experiment planned in `out` (its plan.json), its jobs run from OUT/config.yaml.
StatusOr<Experiment> FromFolder(const std::string& out) {
  Experiment e;
  CLRVIS_ASSIGN_OR_RETURN(e.record, ReadPlanRecord(out));
  e.plan = e.record.options;
  e.plan.out = out;
  e.plan.config = out + "/config.yaml";
  CLRVIS_ASSIGN_OR_RETURN(e.base, LoadRunConfig(e.plan.config));
  e.jobs = PlanJobs(e.plan, e.base);
  if (e.jobs.size() != e.record.jobs.size()) {
    return DataLoss(out + "/plan.json lists " + std::to_string(e.record.jobs.size()) +
                    " jobs; its options give " + std::to_string(e.jobs.size()));
  }
  return e;
}

// Every finished job is one this plan and its build made, and whole; an error names the first
// that is not, and what to do.
Status CheckFinishedJobs(const Experiment& e) {
  for (const JobSpec& j : e.jobs) {
    CLRVIS_ASSIGN_OR_RETURN(const std::optional<JobDone> done, ReadDone(j));
    if (!done) continue;
    CLRVIS_RETURN_IF_ERROR(CheckFinishedJob(e.plan, e.base, j));
    if (!done->build.SameResultsAs(e.record.build)) {
      return FailedPrecondition("the finished job " + j.name + " was run by another build (" +
                                done->build.Describe() + " on " + done->host +
                                ") than the plan's (" + e.record.build.Describe() + "): delete " +
                                j.dir + " to run it again, or give a new --out");
    }
    CLRVIS_RETURN_IF_ERROR(CheckJobComplete(j));
  }
  return Status::Ok();
}

// The folder ready for the jobs: their configs and the plan's record.
Status Prepare(const Experiment& e) {
  CLRVIS_RETURN_IF_ERROR(CheckFinishedJobs(e));
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(e.plan.out + "/jobs"));
  for (const JobSpec& j : e.jobs) {
    if (!j.finished() && j.method.takes_feedback()) {
      CLRVIS_RETURN_IF_ERROR(WriteJobConfig(e.plan, e.base, j));
    }
  }
  return WritePlanRecord(e.plan.out, e.record);
}

int Outputs(const Experiment& e, bool figures) {
  const Status s =
      WriteExperimentOutputs({e.plan, e.record.digest, e.record.build, e.base, e.jobs, figures});
  if (!s.ok()) return Fail("experiment", s);
  std::vector<std::string> unfinished;
  for (const JobSpec& j : e.jobs) {
    if (!j.finished()) unfinished.push_back(j.name);
  }
  std::printf("experiment: %s/results.csv, summary.csv, report.md%s from %zu of %zu jobs\n",
              e.plan.out.c_str(),
              figures ? ", return_vs_human_seconds.png, return_vs_env_steps.png" : "",
              e.jobs.size() - unfinished.size(), e.jobs.size());
  if (unfinished.empty()) return 0;
  std::string names;
  for (const std::string& n : unfinished) names += " " + n;
  std::printf("experiment: not finished:%s (run them, then collect again)\n", names.c_str());
  return 1;
}

// --plan FILE
int WritePlan(const ExperimentArgs& args) {
  auto e = FromCommandLine(args);
  if (!e.ok()) return Fail("experiment", e.status(), 2);
  if (Status s = Prepare(*e); !s.ok()) return Fail("experiment", s, 2);
  std::string lines;
  for (const std::string& line : PlanLines(e->plan.out, e->record)) lines += line + "\n";
  if (Status s = ReplaceFile(args.plan_file, lines); !s.ok()) return Fail("experiment", s, 2);
  std::printf(
      "experiment: %zu jobs of plan %s in %s (one command a line, for GNU parallel or a Slurm "
      "array: deploy/cluster/); then: clrvis experiment --from %s --collect\n",
      e->jobs.size(), e->record.digest.substr(0, 12).c_str(), args.plan_file.c_str(),
      e->plan.out.c_str());
  return 0;
}

// --from OUT --job NAME
int RunPlannedJob(const ExperimentArgs& args) {
  auto e = FromFolder(args.from);
  if (!e.ok()) return Fail("experiment", e.status(), 2);
  if (!args.plan_id.empty() && args.plan_id != e->record.digest) {
    return Fail("experiment",
                FailedPrecondition(args.from + " holds plan " + e->record.digest.substr(0, 12) +
                                   ", not this line's " + args.plan_id.substr(0, 12) +
                                   ": it was planned again since; use the new plan's lines"),
                2);
  }
  const JobSpec* job = nullptr;
  std::string names;
  for (const JobSpec& j : e->jobs) {
    if (j.name == args.job) job = &j;
    names += " " + j.name;
  }
  if (job == nullptr) {
    return Fail("experiment",
                NotFound("no job '" + args.job + "' in the plan of " + args.from + ":" + names), 2);
  }
  std::signal(SIGINT, OnExperimentSignal);
  std::signal(SIGTERM, OnExperimentSignal);
  bool ran = false;
  auto done = RunJob(e->record, e->base, *job, {SelfExecutable(), &experiment_interrupted}, &ran);
  if (!done.ok()) {
    if (done.status().code() == StatusCode::kCancelled) {
      std::printf("experiment: %s\n", done.status().message().c_str());
      return 130;
    }
    return Fail("experiment", done.status(),
                done.status().code() == StatusCode::kFailedPrecondition ? 2 : 1);
  }
  std::printf("experiment: %s %s in %.0f s on %s\n", job->name.c_str(),
              ran ? "done" : "was done already", done->seconds, done->host.c_str());
  return 0;
}

// --collect
int Collect(const ExperimentArgs& args) {
  StatusOr<Experiment> e = args.from.empty() ? FromCommandLine(args) : FromFolder(args.from);
  if (!e.ok()) return Fail("experiment", e.status(), 2);
  if (args.from.empty()) {  // the command line's plan must be the folder's
    auto recorded = ReadPlanRecord(e->plan.out);
    if (!recorded.ok()) return Fail("experiment", recorded.status(), 2);
    if (recorded->digest != e->record.digest) {
      return Fail("experiment",
                  FailedPrecondition(e->plan.out +
                                     " was planned with another config or options "
                                     "(its plan.json) than this command's: collect it with "
                                     "--from " +
                                     e->plan.out),
                  2);
    }
    e->record = *recorded;
  }
  if (Status s = CheckFinishedJobs(*e); !s.ok()) return Fail("experiment", s, 2);
  return Outputs(*e, !args.no_figures);
}

// the jobs on this machine, J at a time, each a line of the plan
int RunHere(const ExperimentArgs& args) {
  auto e = FromCommandLine(args);
  if (!e.ok()) return Fail("experiment", e.status(), 2);
  if (Status s = Prepare(*e); !s.ok()) return Fail("experiment", s, 2);
  size_t already = 0;
  for (const JobSpec& j : e->jobs) already += j.finished();
  std::printf("experiment: %s, %s, %d seed(s): %zu jobs (%zu done before), %d at a time -> %s\n",
              e->base.env.name.c_str(), ExperimentModeTitle(e->plan.mode), e->plan.seeds,
              e->jobs.size(), already, args.jobs, e->plan.out.c_str());
  std::fflush(stdout);
  const std::string self = SelfExecutable(), out = Absolute(e->plan.out);
  const std::string digest = e->record.digest;
  const int64_t per_round = e->base.learner.feedback_interval;
  JobScheduler scheduler(
      e->jobs, args.jobs,
      [&](const JobSpec& job) -> StatusOr<std::vector<std::string>> {
        return std::vector<std::string>{self,        "experiment", "--from", out,
                                        "--plan-id", digest,       "--job",  job.name};
      },
      [per_round](const JobSpec& job) { return ReadJobProgress(job, per_round); });
  std::signal(SIGINT, OnExperimentSignal);
  std::signal(SIGTERM, OnExperimentSignal);
  const auto start = std::chrono::steady_clock::now();
  const Status ran = scheduler.Run(&experiment_interrupted, args.status_every_s);
  if (ran.code() == StatusCode::kCancelled) {
    std::printf("experiment: interrupted; the same command resumes it\n");
    return 130;
  }
  if (!ran.ok()) return Fail("experiment", ran);
  std::printf("experiment: the jobs took %.0f s here (%.0f s of job time in all: jobs.csv)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              scheduler.JobSeconds());
  const int outputs = Outputs(*e, !args.no_figures);
  if (scheduler.count(JobScheduler::State::kFailed) > 0) {
    std::printf("experiment: some jobs failed: run again to retry them\n");
    return 1;
  }
  return outputs;
}

int RunExperiment(const ExperimentArgs& args) {
  if (!args.job.empty()) return RunPlannedJob(args);
  if (args.collect) return Collect(args);
  if (!args.plan_file.empty()) return WritePlan(args);
  return RunHere(args);
}

}  // namespace

void AddExperimentCommand(CLI::App* app) {
  auto args = std::make_shared<ExperimentArgs>();
  auto* cmd = app->add_subcommand(
      "experiment", "CLRVis against DRLHP (and oracle PPO) over seeds, with figures and report");
  auto* config = cmd->add_option("config", args->plan.config,
                                 "run config (deploy/configs/ENV.yaml); not with --from")
                     ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", args->plan.seeds, "seeds (added to env.seed)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--first-seed", args->plan.first_seed,
                  "the first seed: seeds F .. F + N - 1 (held-out seeds, e.g. 100, for choosing "
                  "a setting on seeds that are not reported)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "runs at a time")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--out", args->plan.out, "experiment folder (default runs/experiment-ENV-MODE)");
  cmd->add_option(
         "--mode", args->mode,
         "short: DRLHP gets CLRVis's human seconds per round; long: DRLHP sweeps "
         "--drlhp-totals comparisons over the run; break-even: CLRVis at each "
         "--ranked-clusters M and DRLHP at each --drlhp-per-round budget, and the "
         "seconds a ranking may cost for CLRVis to stay ahead (deploy/experiment/break_even.h); "
         "ablation: CLRVis without the mixed policy, without the reward embedding and without "
         "the contrastive one, beside CLRVis and DRLHP; noise: CLRVis with a simulated human "
         "who errs at each of --noise-levels, beside DRLHP")
      ->check(CLI::IsMember({"short", "long", "break-even", "ablation", "noise"}))
      ->capture_default_str();
  cmd->add_option("--ranked-clusters", args->plan.ranked_clusters,
                  "break-even: the values of M of the CLRVis jobs")
      ->delimiter(',')
      ->check(CLI::Range(2, 64))
      ->capture_default_str();
  cmd->add_option("--drlhp-per-round", args->plan.drlhp_per_round,
                  "break-even: comparisons per round of the DRLHP jobs")
      ->delimiter(',')
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--noise-levels", args->plan.noise_percent,
                  "noise: the simulated human's error rates in percent (0: noise-free)")
      ->delimiter(',')
      ->check(CLI::Range(0, 50))
      ->capture_default_str();
  cmd->add_option("--noise-kind", args->plan.noise_kind,
                  "noise: swap (neighbouring ranked clusters swapped with that probability), mix "
                  "(that share of each ranked cluster's states from its neighbour) or both")
      ->check(CLI::IsMember({"swap", "mix", "both"}))
      ->capture_default_str();
  cmd->add_option("--human-time", args->human_time,
                  "break-even: `clrvis human-time`'s table.csv: each M's modelled seconds "
                  "(charged to its CLRVis jobs and compared with the break-even time)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--drlhp-totals", args->plan.drlhp_totals, "long mode: comparisons per DRLHP run")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->add_option("--drlhp-training", args->plan.drlhp_training,
                  "paper: DRLHP's reward model per the paper's DRLHP table (200 initial epochs, "
                  "2 a round, batch 50) on random-policy states first; clrvis: the config's "
                  "reward_model and states, as CLRVis")
      ->check(CLI::IsMember({"paper", "clrvis"}))
      ->capture_default_str();
  cmd->add_option("--drlhp-selection", args->plan.drlhp_selection,
                  "DRLHP's queries: uniform pairs (the paper's baseline) or disagreement (the "
                  "most disputed of 10x as many pairs by an ensemble of 3 reward models, each on "
                  "a bootstrap of the comparisons, as Christiano et al.)")
      ->check(CLI::IsMember({"uniform", "disagreement"}))
      ->capture_default_str();
  cmd->add_option("--drlhp-epochs-per-round", args->plan.drlhp_epochs_per_round,
                  "DRLHP's fit budget: epochs over its comparisons after each later round "
                  "(default: the paper's 2; with --drlhp-training paper)")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--comparison-seconds", args->plan.comparison_seconds,
                  "the seconds a DRLHP comparison is charged and budgeted (default: the config's "
                  "labeler.drlhp.seconds_per_comparison, the paper's 3 s); the human-time "
                  "model's, `clrvis human-time --compare`, charges both methods by one model")
      ->check(CLI::Range(0.1, 3600.0));
  cmd->add_option("--clrvis-rounds", args->plan.clrvis_rounds,
                  "rounds of the CLRVis runs (default: the config's learner.rounds); the paper's "
                  "long-term figure runs CLRVis longer than DRLHP")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--no-oracle", args->no_oracle, "skip the oracle PPO line");
  cmd->add_flag("--no-figures", args->no_figures, "write the CSVs and report only");
  cmd->add_option("--status-every", args->status_every_s, "seconds between progress lines")
      ->capture_default_str();
  auto* plan = cmd->add_option("--plan", args->plan_file,
                               "plan only: write the experiment's jobs to FILE, one shell command "
                               "a line (`clrvis experiment --from OUT --plan-id ID --job NAME`), "
                               "for GNU parallel or a Slurm job array (deploy/cluster/); the "
                               "folder records the plan");
  auto* from = cmd->add_option("--from", args->from,
                               "the experiment planned in this folder (its plan.json), instead "
                               "of CONFIG and the options: with --job or --collect");
  auto* job = cmd->add_option("--job", args->job,
                              "run this one job of --from's plan here, to its end (from its "
                              "checkpoint if it has one; refused while another runner has it)");
  cmd->add_option("--plan-id", args->plan_id,
                  "with --job: the plan the line belongs to; refused if the folder was planned "
                  "again since")
      ->needs(job);
  auto* collect = cmd->add_flag(
      "--collect", args->collect,
      "run nothing: results, report and figures from the jobs that have finished (wherever "
      "they ran), as a one-machine invocation writes them; with --from, or CONFIG, the options "
      "and --out of the plan");
  job->needs(from)->excludes(plan)->excludes(collect);
  plan->excludes(collect)->excludes(from);
  from->excludes(config);
  cmd->callback([args] {
    if (args->plan.config.empty() && args->from.empty()) {
      ExitCode() =
          Fail("experiment", InvalidArgument("give a run config, or --from a planned folder"), 2);
      return;
    }
    if (!args->from.empty() && args->job.empty() && !args->collect) {
      ExitCode() = Fail("experiment", InvalidArgument("--from needs --job NAME or --collect"), 2);
      return;
    }
    ExitCode() = RunExperiment(*args);
  });
}

}  // namespace clrvis::cli
