// `clrvis experiment CONFIG [--seeds N] [--jobs J] [--out DIR] [--mode short|long] [...]`: the
// paper's comparison on one environment. For each seed s = 0..N-1 (added to env.seed):
//   clrvis-sS   a full CLRVis run (`clrvis run`, the simulated human),
//   drlhp-sS    the same run with the DRLHP labeler (oracle comparisons, 3 s each): in short
//               mode as many per round as fit in CLRVis's seconds per round (the paper's
//               time-limited figure); in long mode one run per --drlhp-totals entry, each
//               with that many comparisons over the run on DRLHP's schedule,
//   oracle-sS   PPO on the oracle reward for the config's env steps (`clrvis oracle`),
// --clrvis-rounds R runs CLRVis for R rounds instead of the config's (as the paper's long-term
// figure). J jobs at a time, each its own process tree with its log in DIR/jobs/NAME/. A job
// that finished is never run again: rerunning the command after an interruption resumes (a
// CLRVis/DRLHP run from its last checkpoint); a finished job whose config differs from what
// the command now asks for is refused. Then DIR/results.csv (tidy: method, env, seed,
// iteration, human_seconds, env_steps, oracle_return), DIR/summary.csv (mean and standard
// error over seeds per method and iteration), the figures (deploy/plot_experiment.gp) and
// DIR/report.md (the numbers read off them).
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include "core/files.h"
#include "deploy/cli.h"
#include "deploy/experiment_report.h"
#include "deploy/run_config.h"
#include "deploy/supervisor.h"

namespace clrvis::cli {
namespace {

using Clock = std::chrono::steady_clock;
std::atomic<bool> experiment_interrupted{false};
void OnExperimentSignal(int) { experiment_interrupted.store(true); }

struct ExperimentArgs {
  std::string config, out, mode = "short";
  int seeds = 5, jobs = 1;
  std::vector<int64_t> drlhp_totals = {1000, 3000, 10000};
  int clrvis_rounds = 0;  // CLRVis's rounds; 0: the config's learner.rounds
  bool no_oracle = false, no_figures = false;
  double status_every_s = 10;
};

struct Job {
  std::string name, method;  // method: clrvis, drlhp (short), drlhp-N (long), oracle
  int seed = 0, rounds = 0;  // rounds: of its run
  std::string dir;
  std::vector<std::string> argv;  // set when it starts
  ChildProcess process;
  Clock::time_point started;
  enum State { kPending, kRunning, kDone, kFailed } state = kPending;
};

bool Exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string SourceRoot() {
  // build/PRESET/deploy/clrvis -> the source tree (the figures' gnuplot script lives there)
  std::string self = SelfExecutable();
  for (int k = 0; k < 4 && !self.empty(); ++k) self = self.substr(0, self.find_last_of('/'));
  return self;
}

// The job's run config: CONFIG with its seed and labeler set for the method.
YAML::Node JobConfig(const std::string& config, const Job& job, const RunConfig& base,
                     const ExperimentArgs& args) {
  YAML::Node root = YAML::LoadFile(config);
  root["env"]["seed"] = base.env.seed + static_cast<uint64_t>(job.seed);
  if (job.method == "clrvis") {
    root["labeler"]["kind"] = "simulated";
    if (job.rounds != base.learner.rounds) root["learner"]["rounds"] = job.rounds;
  } else {
    root["labeler"]["kind"] = "drlhp";
    YAML::Node d = root["labeler"]["drlhp"];
    if (args.mode == "short") {
      d["mode"] = "equal_time";
      d["clrvis_seconds_per_round"] = base.labeler.simulated_human.seconds_per_ranking;
    } else {
      d["mode"] = "schedule";
      d["schedule"]["total"] = std::stoll(job.method.substr(job.method.find('-') + 1));
      d["schedule"]["rounds"] = base.learner.rounds - 1;
      d["schedule"]["steps_per_round"] = base.learner.feedback_interval;
    }
  }
  return root;
}

Status WriteJobConfig(const std::string& config, const Job& job, const RunConfig& base,
                      const ExperimentArgs& args) {
  const YAML::Node root = JobConfig(config, job, base, args);
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(job.dir));
  std::ofstream out(job.dir + "/config.yaml");
  out << "# written by clrvis experiment from " << config << " for " << job.name << "\n"
      << YAML::Dump(root) << "\n";
  if (!out) return IoError("cannot write '" + job.dir + "/config.yaml'");
  // and it must load as a run config
  return LoadRunConfig(job.dir + "/config.yaml").status();
}

// OK when the finished job's config.yaml is the one this invocation would write
Status SameJobConfig(const std::string& config, const Job& job, const RunConfig& base,
                     const ExperimentArgs& args) {
  const std::string path = job.dir + "/config.yaml";
  YAML::Node ran;
  try {
    ran = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return InvalidArgument("'" + path + "': " + e.what());
  }
  if (YAML::Dump(ran) == YAML::Dump(JobConfig(config, job, base, args))) return Status::Ok();
  return FailedPrecondition("the finished job " + job.name + " ran another config (" + path +
                            ") than this invocation asks for (a changed " + config +
                            " or option): give a new --out, or delete " + job.dir +
                            " to run it again");
}

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) row.push_back(f);
    rows.push_back(row);
  }
  return rows;
}

int Column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

// One job's rows: a run's metrics.csv (one per round) or the oracle's curve.csv (one per
// update, thinned to at most 200 points).
std::vector<Row> JobRowsOrThrow(const Job& job) {
  std::vector<Row> out;
  if (job.method == "oracle") {
    const auto rows = ReadCsv(job.dir + "/run/curve.csv");
    if (rows.size() < 2) return out;
    const int steps = Column(rows[0], "env_steps"), ret = Column(rows[0], "mean_oracle_return");
    const size_t every = std::max<size_t>(1, (rows.size() - 1) / 200);
    for (size_t k = 1; k < rows.size(); ++k) {
      if (k % every != 0 && k + 1 != rows.size()) continue;
      Row r{job.method,
            job.seed,
            static_cast<int>(k),
            0,
            std::stod(rows[k][steps]),
            std::stod(rows[k][ret])};
      out.push_back(r);
    }
    return out;
  }
  const auto rows = ReadCsv(job.dir + "/run/metrics.csv");
  if (rows.size() < 2) return out;
  const int round = Column(rows[0], "round"), human = Column(rows[0], "human_seconds"),
            steps = Column(rows[0], "env_steps"), ret = Column(rows[0], "oracle_return");
  const int agree = Column(rows[0], "heldout_agreement"),
            agree_top = Column(rows[0], "heldout_agreement_top");
  auto optional = [](const std::vector<std::string>& row, int column) {
    return column >= 0 && column < static_cast<int>(row.size()) ? std::stod(row[column]) : NAN;
  };
  for (size_t k = 1; k < rows.size(); ++k) {
    Row r{job.method,
          job.seed,
          std::stoi(rows[k][round]),
          std::stod(rows[k][human]),
          std::stod(rows[k][steps]),
          std::stod(rows[k][ret])};
    r.heldout_agreement = optional(rows[k], agree);
    r.heldout_agreement_top = optional(rows[k], agree_top);
    out.push_back(r);
  }
  return out;
}

std::vector<Row> JobRows(const Job& job) {
  try {
    return JobRowsOrThrow(job);
  } catch (const std::exception& e) {  // std::stod / stoi on a row that is not a number
    std::fprintf(stderr, "experiment: %s: a malformed CSV row (%s); its rows are left out\n",
                 job.name.c_str(), e.what());
    return {};
  }
}

int RunExperiment(const ExperimentArgs& args) {
  auto base = LoadRunConfig(args.config);
  if (!base.ok()) return Fail("experiment", base.status(), 2);
  const std::string env = base->env.name;
  const std::string out = args.out.empty() ? "runs/experiment-" + env + "-" + args.mode : args.out;
  if (Status s = MakeDirectories(out + "/jobs"); !s.ok()) return Fail("experiment", s, 2);
  const int64_t total_steps = base->learner.total_steps();

  std::vector<Job> jobs;
  for (int seed = 0; seed < args.seeds; ++seed) {
    std::vector<std::string> methods = {"clrvis"};
    if (args.mode == "short") {
      methods.push_back("drlhp");
    } else {
      for (int64_t t : args.drlhp_totals) methods.push_back("drlhp-" + std::to_string(t));
    }
    if (!args.no_oracle) methods.push_back("oracle");
    for (const std::string& m : methods) {
      Job j;
      j.method = m;
      j.seed = seed;
      j.rounds =
          m == "clrvis" && args.clrvis_rounds > 0 ? args.clrvis_rounds : base->learner.rounds;
      j.name = m + "-s" + std::to_string(seed);
      j.dir = out + "/jobs/" + j.name;
      if (Exists(j.dir + "/DONE")) j.state = Job::kDone;
      jobs.push_back(std::move(j));
    }
  }
  for (const Job& j : jobs) {  // a finished job is reused only if it ran what is asked now
    if (j.state != Job::kDone || j.method == "oracle") continue;
    if (Status s = SameJobConfig(args.config, j, *base, args); !s.ok()) {
      return Fail("experiment", s, 2);
    }
  }
  for (const Job& j : jobs) {
    if (j.state == Job::kDone || j.method == "oracle") continue;
    if (Status s = WriteJobConfig(args.config, j, *base, args); !s.ok()) {
      return Fail("experiment", s, 2);
    }
  }
  const size_t already = static_cast<size_t>(
      std::count_if(jobs.begin(), jobs.end(), [](const Job& j) { return j.state == Job::kDone; }));
  std::printf(
      "experiment: %s, %s-term, %d seed(s): %zu jobs (%zu done before), %d at a time -> %s\n",
      env.c_str(), args.mode.c_str(), args.seeds, jobs.size(), already, args.jobs, out.c_str());
  std::fflush(stdout);

  std::signal(SIGINT, OnExperimentSignal);
  std::signal(SIGTERM, OnExperimentSignal);
  const auto start = Clock::now();
  auto last_status = start;
  std::map<std::string, std::vector<double>> durations;  // by method
  int running = 0;
  while (!experiment_interrupted.load()) {
    for (Job& j : jobs) {  // reap
      if (j.state != Job::kRunning) continue;
      const auto status = j.process.Poll();
      if (!status) continue;
      --running;
      const double s = std::chrono::duration<double>(Clock::now() - j.started).count();
      if (*status == 0) {
        j.state = Job::kDone;
        std::ofstream(j.dir + "/DONE") << s << "\n";
        durations[j.method].push_back(s);
        std::printf("experiment: %s done in %.0f s\n", j.name.c_str(), s);
      } else {
        j.state = Job::kFailed;
        std::printf("experiment: %s failed (%s); its log: %s/job.log\n", j.name.c_str(),
                    DescribeExit(*status).c_str(), j.dir.c_str());
      }
      std::fflush(stdout);
    }
    for (Job& j : jobs) {  // start
      if (running >= args.jobs) break;
      if (j.state != Job::kPending) continue;
      const std::string run = j.dir + "/run";
      if (Status s = MakeDirectories(j.dir); !s.ok()) return Fail("experiment", s);
      if (j.method == "oracle") {
        std::system(("rm -rf '" + run + "'").c_str());  // an oracle job restarts whole
        j.argv = {SelfExecutable(), "oracle",
                  "--env",          env,
                  "--config",       args.config,
                  "--steps",        std::to_string(total_steps),
                  "--seed",         std::to_string(base->env.seed + static_cast<uint64_t>(j.seed)),
                  "--out",          run,
                  "--frames",       "0"};
      } else if (Exists(run + "/learner.ckpt")) {
        j.argv = {SelfExecutable(), "run", "--resume", run, "--status-every", "30"};
      } else {
        std::system(("rm -rf '" + run + "'").c_str());
        j.argv = {SelfExecutable(), "run", j.dir + "/config.yaml", "--out", run,
                  "--status-every", "30"};
      }
      auto p = ChildProcess::Start(j.argv, j.dir + "/job.log", ".");
      if (!p.ok()) return Fail("experiment", p.status());
      j.process = std::move(*p);
      j.started = Clock::now();
      j.state = Job::kRunning;
      ++running;
    }
    if (running == 0) break;
    if (Clock::now() - last_status >= std::chrono::duration<double>(args.status_every_s)) {
      last_status = Clock::now();
      int done = 0, pending = 0;
      double left_s = 0;
      std::string now;
      for (const Job& j : jobs) {
        done += j.state == Job::kDone;
        const auto& d = durations[j.method];
        const double typical =
            d.empty() ? NAN : std::accumulate(d.begin(), d.end(), 0.0) / d.size();
        if (j.state == Job::kPending) ++pending, left_s += typical;
        if (j.state == Job::kRunning) {
          const size_t rounds =
              j.method == "oracle" ? 0 : ReadCsv(j.dir + "/run/metrics.csv").size();
          now += " " + j.name +
                 (j.method == "oracle" ? ""
                                       : " (" + std::to_string(rounds ? rounds - 1 : 0) + "/" +
                                             std::to_string(j.rounds) + " rounds)");
          const double ran = std::chrono::duration<double>(Clock::now() - j.started).count();
          left_s += std::max(0.0, typical - ran);
        }
      }
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      std::printf("[%6.0f s] %d/%zu done, %d pending, running:%s · ETA %s\n", wall, done,
                  jobs.size(), pending, now.c_str(),
                  std::isnan(left_s)
                      ? "after the first job of each method"
                      : (std::to_string(std::lround(left_s / args.jobs)) + " s").c_str());
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (experiment_interrupted.load()) {
    for (Job& j : jobs) {
      if (j.state == Job::kRunning) j.process.Signal(SIGINT);
    }
    for (Job& j : jobs) {
      if (j.state == Job::kRunning) j.process.Wait(std::chrono::seconds(60));
    }
    std::printf("experiment: interrupted; the same command resumes it\n");
    return 130;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();

  // the tidy results, the summary, the report and the figures
  std::vector<Row> rows;
  for (const Job& j : jobs) {
    if (j.state != Job::kDone) continue;
    const auto r = JobRows(j);
    rows.insert(rows.end(), r.begin(), r.end());
  }
  {
    std::ofstream csv(out + "/results.csv");
    csv << "method,env,seed,iteration,human_seconds,env_steps,oracle_return,heldout_agreement,"
           "heldout_agreement_top\n";
    char line[256];
    for (const Row& r : rows) {
      std::snprintf(line, sizeof(line), "%s,%s,%d,%d,%.3f,%.0f,%.6g,%.4f,%.4f\n", r.method.c_str(),
                    env.c_str(), r.seed, r.iteration, r.human_seconds, r.env_steps, r.oracle_return,
                    r.heldout_agreement, r.heldout_agreement_top);
      csv << line;
    }
  }
  const auto summary = Summarise(rows);
  {
    std::ofstream csv(out + "/summary.csv");
    csv << "method,iteration,human_seconds,env_steps,oracle_return_mean,oracle_return_se,seeds\n";
    char line[256];
    for (const auto& [method, points] : summary) {
      for (const auto& [it, p] : points) {
        std::snprintf(line, sizeof(line), "%s,%d,%.3f,%.0f,%.6g,%.6g,%d\n", method.c_str(), it,
                      p.human_seconds, p.env_steps, p.mean, p.se, p.n);
        csv << line;
      }
    }
  }
  double job_s = 0;  // what every job took, also in earlier invocations (DONE holds it)
  for (const Job& j : jobs) {
    std::ifstream done(j.dir + "/DONE");
    double s = 0;
    if (done >> s) job_s += s;
  }
  const ReportInfo info{env, args.mode, args.seeds, args.jobs, job_s, wall};
  std::ofstream(out + "/report.md") << Report(info, rows, summary);
  {  // the oracle's final mean return as a line across the human-seconds axis
    double x0 = INFINITY, x = 0, y = NAN;  // from the axis' first point (> 0: a log axis too)
    std::string methods;  // in the summary's order: drlhp-1000 before drlhp-3000
    for (const auto& [method, points] : summary) {
      if (method == "oracle") {
        if (!points.empty()) y = points.rbegin()->second.mean;
        continue;
      }
      methods += (methods.empty() ? "" : " ") + method;
      for (const auto& [it, p] : points) {
        x0 = std::min(x0, p.human_seconds);
        x = std::max(x, p.human_seconds);
      }
    }
    if (!std::isfinite(x0)) x0 = 0;
    std::ofstream(out + "/oracle_line.csv") << x0 << "," << y << "\n" << x << "," << y << "\n";
    std::ofstream(out + "/methods.txt") << methods << "\n";
  }
  if (!args.no_figures) {
    std::ifstream methods_file(out + "/methods.txt");
    std::string methods;
    std::getline(methods_file, methods);
    // the t-SNE progression of the first CLRVis seed: its first, middle and last round's map
    std::string maps, map_rounds;
    const int rounds = jobs.front().rounds;  // clrvis-s0's
    for (int round : std::set<int>{0, rounds / 2, rounds - 1}) {
      char name[64];
      std::snprintf(name, sizeof(name), "/jobs/clrvis-s0/run/maps/round_%03d.csv", round);
      if (!Exists(out + name)) continue;
      maps += (maps.empty() ? "" : " ") + out + name;
      map_rounds += (map_rounds.empty() ? "" : " ") + std::to_string(round);
    }
    const std::string script = SourceRoot() + "/deploy/plot_experiment.gp";
    const std::string cmd = "gnuplot -e \"dir='" + out + "'; env='" + env + "'; mode='" +
                            args.mode + "'; methods='" + methods + "'; maps='" + maps +
                            "'; maprounds='" + map_rounds + "'\" '" + script + "'";
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "experiment: the figures failed (%s)\n", cmd.c_str());
    }
  }
  const int failed = static_cast<int>(std::count_if(
      jobs.begin(), jobs.end(), [](const Job& j) { return j.state == Job::kFailed; }));
  std::printf(
      "experiment: %s/results.csv, summary.csv, report.md, return_vs_human_seconds.png, "
      "return_vs_env_steps.png (%.0f s)%s\n",
      out.c_str(), wall, failed ? "; some jobs failed: run again to retry them" : "");
  return failed ? 1 : 0;
}

}  // namespace

void AddExperimentCommand(CLI::App* app) {
  auto args = std::make_shared<ExperimentArgs>();
  auto* cmd = app->add_subcommand(
      "experiment", "CLRVis against DRLHP (and oracle PPO) over seeds, with figures and report");
  cmd->add_option("config", args->config, "run config (deploy/configs/ENV.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", args->seeds, "seeds (added to env.seed)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "runs at a time")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--out", args->out, "experiment folder (default runs/experiment-ENV-MODE)");
  cmd->add_option("--mode", args->mode,
                  "short: DRLHP gets CLRVis's human seconds per round; long: DRLHP sweeps "
                  "--drlhp-totals comparisons over the run")
      ->check(CLI::IsMember({"short", "long"}))
      ->capture_default_str();
  cmd->add_option("--drlhp-totals", args->drlhp_totals, "long mode: comparisons per DRLHP run")
      ->delimiter(',');
  cmd->add_option("--clrvis-rounds", args->clrvis_rounds,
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
