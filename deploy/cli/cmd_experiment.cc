// `clrvis experiment CONFIG [--seeds N] [--jobs J] [--out DIR] [--mode short|long] [...]`: the
// paper's comparison on one environment: the jobs of deploy/experiment/experiment_plan.h (CLRVis,
// DRLHP and the oracle's PPO per seed), run J at a time by deploy/experiment/job_scheduler.h,
// resumable (the same command after an interruption goes on; a finished job whose config differs
// from what the command now asks for is refused), then the results
// (deploy/experiment/experiment_results.h), the report (deploy/experiment/experiment_report.h) and
// the figures (deploy/plot_experiment.gp).
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include "core/child_process.h"
#include "core/files.h"
#include "deploy/cli/cli.h"
#include "deploy/experiment/break_even.h"
#include "deploy/experiment/experiment_plan.h"
#include "deploy/experiment/experiment_report.h"
#include "deploy/experiment/experiment_results.h"
#include "deploy/experiment/job_scheduler.h"
#include "deploy/run/run_config.h"
#include "deploy/shipped_files.h"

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
};

// The shipped gnuplot script `name` (compiled in: deploy/shipped_files.h) written into `dir`,
// beside the figures it draws (so they can be drawn again by hand); "" if it cannot be written.
std::string FigureScript(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name;
  if (Status s = ReplaceFile(path, ShippedFile(name)); !s.ok()) {
    std::fprintf(stderr, "experiment: %s\n", s.ToString().c_str());
    return "";
  }
  return path;
}

// The figures: return against human seconds and against env steps, and the t-SNE progression
// of the first CLRVis seed (its first, middle and last round's map).
void DrawFigures(const ExperimentPlanOptions& plan, const std::string& env,
                 const JobSpec& first_clrvis, const std::map<int, MapGapPoint>& gaps) {
  std::ifstream methods_file(plan.out + "/methods.txt");
  std::string methods;
  std::getline(methods_file, methods);
  std::string maps, map_rounds, map_gaps;
  for (int round : std::set<int>{0, first_clrvis.rounds / 2, first_clrvis.rounds - 1}) {
    char name[32];
    std::snprintf(name, sizeof(name), "/maps/round_%03d.csv", round);
    const std::string map = first_clrvis.run_dir() + name;
    if (!PathExists(map)) continue;
    maps += (maps.empty() ? "" : " ") + map;
    map_rounds += (map_rounds.empty() ? "" : " ") + std::to_string(round);
    char gap[32];
    const auto it = gaps.find(round);
    std::snprintf(gap, sizeof(gap), "%.2f",
                  it == gaps.end() ? std::nan("") : it->second.first_seed_ratio);
    map_gaps += (map_gaps.empty() ? "" : " ") + std::string(gap);
  }
  const std::string script = FigureScript(plan.out, "plot_experiment.gp");
  if (script.empty()) return;
  const std::string cmd = "gnuplot -e \"dir='" + plan.out + "'; env='" + env + "'; mode='" +
                          ExperimentModeName(plan.mode) + "'; methods='" + methods + "'; maps='" +
                          maps + "'; maprounds='" + map_rounds + "'; mapgaps='" + map_gaps +
                          "'\" '" + script + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "experiment: the figures failed (%s)\n", cmd.c_str());
  }
}

// The break-even figure (deploy/plot_break_even.gp) from break_even.csv and drlhp_budgets.csv.
void DrawBreakEven(const std::string& dir, const std::string& env) {
  const std::string script = FigureScript(dir, "plot_break_even.gp");
  if (script.empty()) return;
  const std::string cmd = "gnuplot -e \"dir='" + dir + "'; env='" + env + "'\" '" + script + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "experiment: the break-even figure failed (%s)\n", cmd.c_str());
  }
}

int RunExperiment(ExperimentArgs args) {
  ExperimentPlanOptions& plan = args.plan;
  plan.mode = args.mode == "long"         ? ExperimentMode::kLong
              : args.mode == "break-even" ? ExperimentMode::kBreakEven
                                          : ExperimentMode::kShort;
  plan.oracle = !args.no_oracle;
  auto base = LoadRunConfig(plan.config);
  if (!base.ok()) return Fail("experiment", base.status(), 2);
  const std::string env = base->env.name;
  if (plan.mode == ExperimentMode::kBreakEven && !args.human_time.empty()) {
    auto seconds = ReadRankingSeconds(args.human_time, env);
    if (!seconds.ok()) return Fail("experiment", seconds.status(), 2);
    plan.ranking_seconds = *seconds;
  }
  if (plan.out.empty()) plan.out = "runs/experiment-" + env + "-" + args.mode;
  if (Status s = MakeDirectories(plan.out + "/jobs"); !s.ok()) return Fail("experiment", s, 2);

  // the jobs: finished ones are reused only if they ran what is asked now
  const std::vector<JobSpec> jobs = PlanJobs(plan, *base);
  size_t already = 0;
  for (const JobSpec& j : jobs) {
    if (j.finished()) {
      ++already;
      if (Status s = CheckFinishedJob(plan, *base, j); !s.ok()) return Fail("experiment", s, 2);
    } else if (j.method.takes_feedback()) {
      if (Status s = WriteJobConfig(plan, *base, j); !s.ok()) return Fail("experiment", s, 2);
    }
  }
  const std::string kind = args.mode == "break-even" ? "break-even sweep" : args.mode + "-term";
  std::printf("experiment: %s, %s, %d seed(s): %zu jobs (%zu done before), %d at a time -> %s\n",
              env.c_str(), kind.c_str(), plan.seeds, jobs.size(), already, args.jobs,
              plan.out.c_str());
  std::fflush(stdout);

  const std::string self = SelfExecutable();
  JobScheduler scheduler(
      jobs, args.jobs,
      [&](const JobSpec& job) -> StatusOr<std::vector<std::string>> {
        const JobCommand command = CommandOf(plan, *base, job, self);
        if (command.fresh) std::system(("rm -rf '" + job.run_dir() + "'").c_str());
        return command.argv;
      },
      [&](const JobSpec& job) { return ReadJobProgress(job, base->learner.feedback_interval); });
  std::signal(SIGINT, OnExperimentSignal);
  std::signal(SIGTERM, OnExperimentSignal);
  const auto start = std::chrono::steady_clock::now();
  const Status ran = scheduler.Run(&experiment_interrupted, args.status_every_s);
  if (ran.code() == StatusCode::kCancelled) {
    std::printf("experiment: interrupted; the same command resumes it\n");
    return 130;
  }
  if (!ran.ok()) return Fail("experiment", ran);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // the tidy results, the summary, the report and the figures
  std::vector<Row> rows;
  for (size_t j = 0; j < jobs.size(); ++j) {
    if (scheduler.state(j) != JobScheduler::State::kDone) continue;
    const std::vector<Row> r = ReadJobRows(jobs[j]);
    rows.insert(rows.end(), r.begin(), r.end());
  }
  const Summary summary = Summarise(rows);
  for (const Status& s : {WriteResults(plan.out, env, rows), WriteSummary(plan.out, summary),
                          WriteFigureInputs(plan.out, summary,
                                            /*from_zero=*/plan.mode != ExperimentMode::kLong)}) {
    if (!s.ok()) return Fail("experiment", s);
  }
  ReportInfo info{env, args.mode, plan.seeds, args.jobs, scheduler.JobSeconds(), wall, {}};
  // the CLRVis job of the t-SNE progression and the end behaviour: seed 0's, at the config's M
  // in a break-even sweep
  const JobSpec* first_clrvis = &jobs.front();
  for (const JobSpec& j : jobs) {
    if (j.seed == 0 && j.method.kind == ExperimentMethod::Kind::kClrvis &&
        j.method.ranked_clusters == base->labeler.simulated_human.ranked_clusters) {
      first_clrvis = &j;
    }
  }
  info.map_gaps = ReadMapGaps(jobs, first_clrvis->name);
  std::string report = Report(info, rows, summary);
  if (plan.mode == ExperimentMode::kBreakEven) {
    const double per_comparison = base->labeler.drlhp.seconds_per_comparison;
    const BreakEven analysis = AnalyseBreakEven(rows, plan.ranking_seconds, per_comparison);
    if (Status s = WriteBreakEven(plan.out, analysis); !s.ok()) return Fail("experiment", s);
    report += "\n" + BreakEvenSection(analysis, per_comparison);
  }
  std::ofstream(plan.out + "/report.md") << report;
  if (!args.no_figures) {
    DrawFigures(plan, env, *first_clrvis, info.map_gaps);
    if (plan.mode == ExperimentMode::kBreakEven) DrawBreakEven(plan.out, env);
    // what the first CLRVis seed's agent does at the end (the paper's end-behaviour figure)
    double oracle_return = 0;
    if (const Status s = WriteEndBehaviour(first_clrvis->run_dir(), plan.out + "/end_behaviour.png",
                                           8, &oracle_return);
        !s.ok()) {
      std::fprintf(stderr, "experiment: no end_behaviour.png (%s)\n", s.ToString().c_str());
    } else {
      std::printf(
          "experiment: end_behaviour.png: an episode of %s's final policy, oracle return "
          "%.3f\n",
          first_clrvis->name.c_str(), oracle_return);
    }
  }
  const int failed = scheduler.count(JobScheduler::State::kFailed);
  std::printf(
      "experiment: %s/results.csv, summary.csv, report.md, return_vs_human_seconds.png, "
      "return_vs_env_steps.png (%.0f s)%s\n",
      plan.out.c_str(), wall, failed ? "; some jobs failed: run again to retry them" : "");
  return failed ? 1 : 0;
}

}  // namespace

void AddExperimentCommand(CLI::App* app) {
  auto args = std::make_shared<ExperimentArgs>();
  auto* cmd = app->add_subcommand(
      "experiment", "CLRVis against DRLHP (and oracle PPO) over seeds, with figures and report");
  cmd->add_option("config", args->plan.config, "run config (deploy/configs/ENV.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", args->plan.seeds, "seeds (added to env.seed)")
      ->check(CLI::Range(1, 100))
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
         "seconds a ranking may cost for CLRVis to stay ahead (deploy/experiment/break_even.h)")
      ->check(CLI::IsMember({"short", "long", "break-even"}))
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
  cmd->add_option("--clrvis-rounds", args->plan.clrvis_rounds,
                  "rounds of the CLRVis runs (default: the config's learner.rounds); the paper's "
                  "long-term figure runs CLRVis longer than DRLHP")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--no-oracle", args->no_oracle, "skip the oracle PPO line");
  cmd->add_flag("--no-figures", args->no_figures, "write the CSVs and report only");
  cmd->add_option("--status-every", args->status_every_s, "seconds between progress lines")
      ->capture_default_str();
  cmd->callback([args] { ExitCode() = RunExperiment(*args); });
}

}  // namespace clrvis::cli
