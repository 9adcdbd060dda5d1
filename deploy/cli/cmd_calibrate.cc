// `clrvis calibrate LOG.jsonl...`: the seconds a real person took per ranking, per environment,
// from the human labeler's logs (labeler.human.log_file), and the config line that charges the
// simulated human the same (the paper uses the average of a few real sessions).
#include <cstdio>
#include <iostream>

#include "deploy/cli/cli.h"
#include "labeler/calibration.h"

namespace clrvis::cli {
namespace {

struct CalibrateArgs {
  std::vector<std::string> logs;
  CalibrationOptions options;
};

int RunCalibrate(const CalibrateArgs& args) {
  auto times = CalibrateFromLogs(args.logs, args.options);
  if (!times.ok()) return Fail("calibrate", times.status(), 2);
  std::printf("%-14s %5s %8s %8s %8s %8s %8s\n", "env", "n", "mean_s", "median_s", "min_s", "max_s",
              "stderr_s");
  for (const auto& [env, t] : *times) {
    std::printf("%-14s %5zu %8.1f %8.1f %8.1f %8.1f %8.1f\n",
                env.empty() ? "(unnamed)" : env.c_str(), t.seconds.size(), t.mean, t.median, t.min,
                t.max, t.standard_error);
  }
  std::printf("\nconfig (deploy/configs/ENV.yaml), the average as in the paper:\n");
  for (const auto& [env, t] : *times) {
    std::printf(
        "  %s: labeler: {simulated_human: {seconds_per_ranking: %.1f}, "
        "drlhp: {clrvis_seconds_per_round: %.1f}}\n",
        env.empty() ? "(unnamed)" : env.c_str(), t.mean, t.mean);
  }
  return 0;
}

}  // namespace

void AddCalibrateCommand(CLI::App* app) {
  auto args = std::make_shared<CalibrateArgs>();
  auto* cmd = app->add_subcommand(
      "calibrate",
      "Seconds per ranking of real labeling sessions (the human labeler's JSONL "
      "logs), per environment, as simulated-human config");
  cmd->add_option("logs", args->logs, "ranking logs (labeler.human.log_file)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--skip-first", args->options.skip_first,
                  "leave out each log's first N rankings (learning the page)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] { ExitCode() = RunCalibrate(*args); });
}

}  // namespace clrvis::cli
