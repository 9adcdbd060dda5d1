// `clrvis calibrate [LOG.jsonl...] [--comparisons LOG.jsonl...]`: the seconds a real person took
// per ranking (the ranking page's logs) and per comparison (the comparison page's), per
// environment, from the human labeler's logs (labeler.human.log_file), and the config line
// that charges the simulated labelers the same (the paper uses the average of a few real
// sessions).
#include <cstdio>
#include <iostream>
#include <set>

#include "deploy/cli/cli.h"
#include "labeler/calibration.h"

namespace clrvis::cli {
namespace {

struct CalibrateArgs {
  std::vector<std::string> logs;
  std::vector<std::string> comparison_logs;
  CalibrationOptions options;
};

using Times = std::map<std::string, LabelingTimes>;

const char* EnvName(const std::string& env) { return env.empty() ? "(unnamed)" : env.c_str(); }

void PrintTimes(const char* title, const Times& times, bool comparisons) {
  std::printf("%s\n%-14s %5s %8s %8s %8s %8s %8s", title, "env", "n", "mean_s", "median_s", "min_s",
              "max_s", "stderr_s");
  if (comparisons) std::printf(" %7s %8s", "skipped", "usable_s");
  std::printf("\n");
  for (const auto& [env, t] : times) {
    std::printf("%-14s %5zu %8.2f %8.2f %8.2f %8.2f %8.2f", EnvName(env), t.seconds.size(), t.mean,
                t.median, t.min, t.max, t.standard_error);
    if (comparisons) std::printf(" %7d %8.2f", t.skipped, t.per_usable);
    std::printf("\n");
  }
}

int RunCalibrate(const CalibrateArgs& args) {
  if (args.logs.empty() && args.comparison_logs.empty()) {
    return Fail("calibrate",
                InvalidArgument("give ranking logs (LOG.jsonl...), comparison logs "
                                "(--comparisons LOG.jsonl...), or both"),
                2);
  }
  Times rankings, comparisons;
  if (!args.logs.empty()) {
    auto times = CalibrateFromLogs(args.logs, args.options);
    if (!times.ok()) return Fail("calibrate", times.status(), 2);
    rankings = std::move(*times);
    PrintTimes("seconds a ranking:", rankings, false);
  }
  if (!args.comparison_logs.empty()) {
    auto times = CalibrateFromComparisonLogs(args.comparison_logs, args.options);
    if (!times.ok()) return Fail("calibrate", times.status(), 2);
    comparisons = std::move(*times);
    if (!rankings.empty()) std::printf("\n");
    PrintTimes(
        "seconds a comparison (an answer's; a skipped pair costs its seconds too, so a usable "
        "comparison costs usable_s):",
        comparisons, true);
  }
  std::set<std::string> envs;
  for (const auto& [env, t] : rankings) envs.insert(env);
  for (const auto& [env, t] : comparisons) envs.insert(env);
  std::printf("\nconfig (deploy/configs/ENV.yaml), the average as in the paper:\n");
  for (const std::string& env : envs) {
    const auto ranking = rankings.find(env);
    const auto comparison = comparisons.find(env);
    char text[64];
    std::string simulated, drlhp;
    if (ranking != rankings.end()) {
      std::snprintf(text, sizeof(text), "%.1f", ranking->second.mean);
      simulated = std::string("simulated_human: {seconds_per_ranking: ") + text + "}";
      drlhp = std::string("clrvis_seconds_per_round: ") + text;
    }
    if (comparison != comparisons.end() && comparison->second.per_usable > 0) {
      std::snprintf(text, sizeof(text), "%.2f", comparison->second.per_usable);
      drlhp += (drlhp.empty() ? "" : ", ") + std::string("seconds_per_comparison: ") + text;
    }
    if (drlhp.empty()) continue;
    std::printf("  %s: labeler: {%s%sdrlhp: {%s}}\n", EnvName(env), simulated.c_str(),
                simulated.empty() ? "" : ", ", drlhp.c_str());
  }
  for (const auto& [env, t] : comparisons) {
    if (t.per_usable == 0) {
      std::printf("  (%s: every answer was a skip: no seconds a comparison to charge)\n",
                  EnvName(env));
      continue;
    }
    std::printf(
        "  (%s: `clrvis experiment --comparison-seconds %.2f` charges DRLHP the same in an "
        "experiment)\n",
        EnvName(env), t.per_usable);
  }
  return 0;
}

}  // namespace

void AddCalibrateCommand(CLI::App* app) {
  auto args = std::make_shared<CalibrateArgs>();
  auto* cmd = app->add_subcommand(
      "calibrate",
      "Seconds per ranking and per comparison of real labeling sessions (the human labeler's "
      "JSONL logs), per environment, as the simulated labelers' config");
  cmd->add_option("logs", args->logs, "ranking logs (labeler.human.log_file of the rank task)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--comparisons", args->comparison_logs,
                  "comparison logs (labeler.human.log_file of the compare task)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--skip-first", args->options.skip_first,
                  "leave out each log's first N rankings or answers (learning the page)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] { ExitCode() = RunCalibrate(*args); });
}

}  // namespace clrvis::cli
