#include "deploy/experiment/experiment_plan.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "core/files.h"
#include "core/yaml_fields.h"

namespace clrvis::cli {
namespace {

using Kind = ExperimentMethod::Kind;

// A number as a person writes it: the shortest decimal that reads back as `x` (yaml-cpp
// writes 165.6 as 165.59999999999999, so a job's config would not be the text of another
// mode's job with the same settings, and could not be reused as it)
std::string AsWritten(double x) {
  char text[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof(text), "%.*g", digits, x);
    if (std::strtod(text, nullptr) == x) break;
  }
  return text;
}

// Two configs that read as the same values: the same tree, each scalar the same text or the
// same number (a build before AsWritten wrote 0.0003 as 0.00029999999999999997).
bool SameValues(const YAML::Node& a, const YAML::Node& b) {
  if (a.Type() != b.Type()) return false;
  if (a.IsScalar()) {
    const std::string& x = a.Scalar();
    const std::string& y = b.Scalar();
    if (x == y) return true;
    char *x_end = nullptr, *y_end = nullptr;
    const double dx = std::strtod(x.c_str(), &x_end), dy = std::strtod(y.c_str(), &y_end);
    return !x.empty() && !y.empty() && *x_end == '\0' && *y_end == '\0' && dx == dy;
  }
  if (a.IsSequence()) {
    if (a.size() != b.size()) return false;
    for (size_t k = 0; k < a.size(); ++k) {
      if (!SameValues(a[k], b[k])) return false;
    }
    return true;
  }
  if (a.IsMap()) {
    if (a.size() != b.size()) return false;
    for (const auto& entry : a) {
      const YAML::Node other = b[entry.first.Scalar()];
      if (!other.IsDefined() || !SameValues(entry.second, other)) return false;
    }
    return true;
  }
  return true;  // both null
}

// The job's run config: the experiment's with its seed and labeler set for the method.
YAML::Node JobConfig(const ExperimentPlanOptions& options, const RunConfig& base,
                     const JobSpec& job) {
  // the text LoadRunConfig checked (CheckYamlTree) and read into `base`
  YAML::Node root = YAML::LoadFile(options.config);
  root["env"]["seed"] = base.env.seed + static_cast<uint64_t>(job.seed);
  if (job.method.kind == Kind::kClrvis) {
    root["labeler"]["kind"] = "simulated";
    if (const int m = job.method.ranked_clusters; m > 0) {
      root["labeler"]["simulated_human"]["ranked_clusters"] = m;
      const auto seconds = options.ranking_seconds.find(m);
      if (seconds != options.ranking_seconds.end()) {
        root["labeler"]["simulated_human"]["seconds_per_ranking"] = AsWritten(seconds->second);
      }
    }
    using Ablation = ExperimentMethod::Ablation;
    switch (job.method.ablation) {
      case Ablation::kNone:
        break;
      case Ablation::kNoMixedPolicy:
        root["learner"]["mixed_policy"] = false;
        break;
      case Ablation::kContrastiveOnly:
        root["embedder"]["blocks"] = "contrastive";
        break;
      case Ablation::kRewardOnly:
        root["embedder"]["blocks"] = "reward";
        break;
    }
    if (const int p = job.method.noise_percent; p > 0) {
      YAML::Node noise = root["labeler"]["simulated_human"]["noise"];
      const std::string rate = AsWritten(p / 100.0);
      if (options.noise_kind != "mix") noise["swap"] = rate;
      if (options.noise_kind != "swap") noise["mix"] = rate;
    }
    if (job.rounds != base.learner.rounds) root["learner"]["rounds"] = job.rounds;
    return root;
  }
  root["labeler"]["kind"] = "drlhp";
  YAML::Node drlhp = root["labeler"]["drlhp"];
  const double each = SecondsPerComparison(options, base);
  if (options.comparison_seconds > 0) drlhp["seconds_per_comparison"] = AsWritten(each);
  if (job.method.drlhp_per_round > 0) {  // B comparisons a round: B * 3 s of CLRVis's time
    drlhp["mode"] = "equal_time";
    drlhp["clrvis_seconds_per_round"] = AsWritten(job.method.drlhp_per_round * each);
  } else if (options.mode != ExperimentMode::kLong) {  // at CLRVis's seconds a round
    drlhp["mode"] = "equal_time";
    drlhp["clrvis_seconds_per_round"] = AsWritten(base.labeler.simulated_human.seconds_per_ranking);
  } else {
    drlhp["mode"] = "schedule";
    drlhp["schedule"]["total"] = job.method.drlhp_total;
    drlhp["schedule"]["rounds"] = base.learner.rounds - 1;
    drlhp["schedule"]["steps_per_round"] = base.learner.feedback_interval;
  }
  if (options.drlhp_training == "paper") {  // the paper's Table 1 and appendix "DRLHP"
    YAML::Node model = root["reward_model"];
    model["schedule"] = "epochs";
    model["initial_epochs"] = 200;
    model["epochs_per_round"] =
        options.drlhp_epochs_per_round > 0 ? options.drlhp_epochs_per_round : 2;
    model["batch_size"] = 50;
    model["learning_rate"] = AsWritten(3e-4);
    root["learner"]["first_round_states"] = "random";
  }
  if (options.drlhp_selection == "disagreement") {
    drlhp["query_selection"] = "disagreement";
    root["reward_model"]["ensemble"] = kDrlhpEnsemble;
  }
  return root;
}

}  // namespace

bool JobSpec::finished() const { return PathExists(dir + "/DONE"); }

double SecondsPerComparison(const ExperimentPlanOptions& options, const RunConfig& base) {
  return options.comparison_seconds > 0 ? options.comparison_seconds
                                        : base.labeler.drlhp.seconds_per_comparison;
}

bool RunsOracle(const ExperimentPlanOptions& options) {
  return options.oracle &&
         (options.mode == ExperimentMode::kShort || options.mode == ExperimentMode::kLong);
}

std::vector<JobSpec> PlanJobs(const ExperimentPlanOptions& options, const RunConfig& base) {
  std::vector<ExperimentMethod> methods;
  using Ablation = ExperimentMethod::Ablation;
  if (options.mode == ExperimentMode::kBreakEven) {
    for (int m : options.ranked_clusters) methods.push_back(ExperimentMethod::Clrvis(m));
    for (int b : options.drlhp_per_round) methods.push_back(ExperimentMethod::DrlhpPerRound(b));
  } else if (options.mode == ExperimentMode::kAblation) {
    methods.push_back(ExperimentMethod::Clrvis());
    for (Ablation a :
         {Ablation::kNoMixedPolicy, Ablation::kContrastiveOnly, Ablation::kRewardOnly}) {
      methods.push_back(ExperimentMethod::ClrvisWithout(a));
    }
    methods.push_back(ExperimentMethod::Drlhp());
  } else if (options.mode == ExperimentMode::kNoise) {
    for (int p : options.noise_percent) methods.push_back(ExperimentMethod::NoisyClrvis(p));
    methods.push_back(ExperimentMethod::Drlhp());
  } else {
    methods.push_back(ExperimentMethod::Clrvis());
    if (options.mode == ExperimentMode::kShort) {
      methods.push_back(ExperimentMethod::Drlhp());
    } else {
      for (int64_t total : options.drlhp_totals) {
        methods.push_back(ExperimentMethod::Drlhp(total));
      }
    }
    if (RunsOracle(options)) methods.push_back(ExperimentMethod::Oracle());
  }
  std::vector<JobSpec> jobs;
  for (int seed = options.first_seed; seed < options.first_seed + options.seeds; ++seed) {
    for (const ExperimentMethod& m : methods) {
      JobSpec j;
      j.method = m;
      j.seed = seed;
      j.rounds = m.kind == Kind::kClrvis && options.clrvis_rounds > 0 ? options.clrvis_rounds
                                                                      : base.learner.rounds;
      j.name = m.Name() + "-s" + std::to_string(seed);
      j.dir = options.out + "/jobs/" + j.name;
      jobs.push_back(j);
    }
  }
  return jobs;
}

Status WriteJobConfig(const ExperimentPlanOptions& options, const RunConfig& base,
                      const JobSpec& job) {
  const YAML::Node root = JobConfig(options, base, job);
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(job.dir));
  const std::string path = job.dir + "/config.yaml";
  // atomically: a runner of the job on another host may be reading it
  CLRVIS_RETURN_IF_ERROR(ReplaceFile(path, "# written by clrvis experiment from " + options.config +
                                               " for " + job.name + "\n" + YAML::Dump(root) +
                                               "\n"));
  return LoadRunConfig(path).status();  // and it must load as a run config
}

Status CheckFinishedJob(const ExperimentPlanOptions& options, const RunConfig& base,
                        const JobSpec& job) {
  if (!job.method.takes_feedback()) return Status::Ok();  // runs the experiment's config
  const std::string path = job.dir + "/config.yaml";
  CLRVIS_ASSIGN_OR_RETURN(const YAML::Node ran, LoadYamlFile(path));
  if (SameValues(ran, JobConfig(options, base, job))) return Status::Ok();
  return FailedPrecondition("the finished job " + job.name + " ran another config (" + path +
                            ") than this invocation asks for (a changed " + options.config +
                            " or option): give a new --out, or delete " + job.dir +
                            " to run it again");
}

JobCommand CommandOf(const ExperimentPlanOptions& options, const RunConfig& base,
                     const JobSpec& job, const std::string& clrvis) {
  const std::string run = job.run_dir();
  if (!job.method.takes_feedback()) {  // an oracle job goes on from its last checkpoint
    JobCommand c{{clrvis, "oracle", "--env", base.env.name, "--config", options.config, "--steps",
                  std::to_string(base.learner.total_steps()), "--seed",
                  std::to_string(base.env.seed + static_cast<uint64_t>(job.seed)), "--out", run,
                  "--frames", "0", "--save-every", std::to_string(kOracleSaveEvery)},
                 true};
    if (PathExists(run + "/checkpoint.ckpt")) {
      c.argv.insert(c.argv.end(), {"--resume", run + "/checkpoint.ckpt"});
      c.fresh = false;
    }
    return c;
  }
  if (PathExists(run + "/learner.ckpt")) {
    return {{clrvis, "run", "--resume", run, "--status-every", "30", "--no-dashboard"}, false};
  }
  return {{clrvis, "run", job.dir + "/config.yaml", "--out", run, "--status-every", "30",
           "--no-dashboard"},
          true};
}

}  // namespace clrvis::cli
