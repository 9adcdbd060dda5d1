// `clrvis human-time CAPTURE.mcap... --config RUN.yaml --out DIR`: the modelled seconds of the
// simulated human's rankings, measured in the real labeling page. For every round of each
// capture (a run's LabelFrames and StateMaps, recorded by `clrvis record`; deploy/human_time.sh
// makes them) and every M of --ranked-clusters, it serves the round's map and images with the
// labeler's HTTP server, has the scripted person of labeler/web/tools/human_time_driver.mjs
// give the simulated human's ranking of it in Chromium (labeler/human_time_plan.h), checks
// that the ranking the server received is the planned one, and converts the operations the
// person performed to seconds (labeler/human_time_model.h). Writes DIR/rankings.csv (one row
// per ranking, by operator) and DIR/table.csv (per M: mean, s.d., median, min, max). With
// --compare, DRLHP's comparisons on the comparison page instead (deploy/cli/human_time_compare.cc).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "core/child_process.h"
#include "core/dds/captured_rounds.h"
#include "core/files.h"
#include "deploy/cli/cli.h"
#include "deploy/cli/human_time_rounds.h"
#include "deploy/experiment/experiment_stats.h"
#include "deploy/experiment/human_time_tables.h"
#include "deploy/run/run_config.h"
#include "labeler/human_server.h"
#include "labeler/human_time_model.h"
#include "labeler/human_time_plan.h"

namespace clrvis::cli {
namespace {

using namespace std::chrono_literals;

// States of the plan not in the submitted cluster at the same rank, and the reverse.
size_t OffPlan(const RankingPlan& plan, const ClusterRanking& got) {
  size_t off = 0;
  for (size_t c = 0; c < std::max(plan.clusters.size(), got.clusters.size()); ++c) {
    std::vector<uint64_t> a = c < plan.clusters.size() ? plan.clusters[c] : std::vector<uint64_t>{};
    std::vector<uint64_t> b = c < got.clusters.size() ? got.clusters[c] : std::vector<uint64_t>{};
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    std::vector<uint64_t> diff;
    std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(diff));
    off += diff.size();
  }
  return off;
}

int RunHumanTime(const HumanTimeArgs& args) {
  auto config = LoadRunConfig(args.config);
  if (!config.ok()) return Fail("human-time", config.status(), 2);
  if (Status s = args.klm.Validate(); !s.ok()) return Fail("human-time", s, 2);
  std::vector<int> ms = args.ranked_clusters;
  if (ms.empty()) ms.push_back(config->labeler.simulated_human.ranked_clusters);

  // every capture read first: a bad one is refused before anything starts
  std::vector<std::vector<CapturedRound>> captures;
  for (const std::string& path : args.captures) {
    auto rounds = ReadRounds(path);
    if (!rounds.ok()) return Fail("human-time", rounds.status(), 2);
    captures.push_back(std::move(*rounds));
  }
  if (Status s = MakeDirectories(args.out); !s.ok()) return Fail("human-time", s);
  // the page drivers' output of this command alone (each driver appends to it)
  std::remove((args.out + "/driver.log").c_str());
  if (args.compare) return RunComparisonTime(args, captures);

  PageBox<ClusterRanking> box;
  HumanServerOptions server_options;
  server_options.labeler_id = "human-time";
  auto server = HumanLabelServer::Start(
      server_options,
      [&box](const ClusterRanking& r, const StateObservations&) { return box.Put(r); });
  if (!server.ok()) return Fail("human-time", server.status());

  std::ostringstream rows;
  rows << "env,capture,round,ranked_clusters,states_ranked,hovers,clicks,strokes,remove_strokes,"
          "stroke_px,steering_id,keys,pointer_px,off_plan_states,mental_s,pointing_s,buttons_s,"
          "keys_s,homing_s,steering_s,seconds\n";
  std::map<int, std::vector<double>> seconds_by_m;
  uint32_t served = 0;
  const auto started = std::chrono::steady_clock::now();
  for (size_t capture = 0; capture < captures.size(); ++capture) {
    for (const CapturedRound& round : captures[capture]) {
      if (!args.rounds.empty() && std::find(args.rounds.begin(), args.rounds.end(),
                                            static_cast<int>(round.round)) == args.rounds.end()) {
        continue;
      }
      for (int m : ms) {
        SimulatedHumanConfig human = config->labeler.simulated_human;
        human.ranked_clusters = m;
        auto plan = PlanRanking(round.points, human, args.inspect);
        if (!plan.ok()) return Fail("human-time", plan.status(), 2);
        const std::string tag = args.out + "/ranking_" + std::to_string(served);
        if (Status s = ReplaceFile(tag + ".plan.json", PlanJson(*plan)); !s.ok()) {
          return Fail("human-time", s);
        }
        (*server)->SetMap(served, round.states);
        std::vector<std::string> argv = {
            args.node,    args.driver,        "--url", (*server)->Url(),
            "--plan",     tag + ".plan.json", "--out", tag + ".result.json",
            "--chromium", args.chromium};
        if (args.keep) {
          argv.insert(argv.end(),
                      {"--screenshot", args.out + "/round" + std::to_string(round.round) + "_m" +
                                           std::to_string(m) + ".png"});
        }
        ChildOptions child;
        child.argv = argv;
        child.log_file = args.out + "/driver.log";
        auto driver = ChildProcess::Start(child);
        if (!driver.ok()) return Fail("human-time", driver.status());
        const std::optional<int> exit = driver->Wait(600s);
        if (exit != std::optional<int>(0)) {
          return Fail(
              "human-time",
              Internal("the page driver failed on " + args.captures[capture] + " round " +
                       std::to_string(round.round) + " M " + std::to_string(m) + " (" +
                       (exit ? DescribeExit(*exit) : "timed out") + "): see " + child.log_file));
        }
        std::vector<ClusterRanking> taken = box.TakeAtLeast(1, 10s);
        if (taken.empty()) {
          return Fail("human-time", Internal("the page said submitted; no ranking came"));
        }
        const std::optional<ClusterRanking> got = taken.back();
        auto text = ReadFileUpTo(tag + ".result.json", 64 << 20);
        if (!text.ok()) return Fail("human-time", text.status());
        auto operations = OperationsFromJson(*text, tag + ".result.json");
        if (!operations.ok()) return Fail("human-time", operations.status());
        if (!args.keep) {
          unlink((tag + ".plan.json").c_str());
          unlink((tag + ".result.json").c_str());
        }
        const HumanTime t =
            ModelHumanTime(*operations, static_cast<int>(plan->clusters.size()), args.klm);
        size_t states = 0;
        for (const auto& c : plan->clusters) states += c.size();
        const size_t off_plan = OffPlan(*plan, *got);
        char line[512];
        std::snprintf(line, sizeof(line),
                      "%s,%zu,%u,%d,%zu,%d,%d,%d,%d,%.0f,%.1f,%d,%.0f,%zu,%.2f,%.2f,%.2f,%.2f,"
                      "%.2f,%.2f,%.2f\n",
                      config->env.name.c_str(), capture, round.round, m, states, t.hovers, t.clicks,
                      t.strokes, t.remove_strokes, t.stroke_px, t.steering_id, t.keys, t.pointer_px,
                      off_plan, t.mental, t.pointing, t.buttons, t.keystrokes, t.homing, t.steering,
                      t.Total());
        rows << line;
        seconds_by_m[m].push_back(t.Total());
        ++served;
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        std::printf(
            "human-time: capture %zu round %u M %2d: %3d hovers %2d strokes -> %6.1f s "
            "(%zu states off the plan) [%.0f s]\n",
            capture, round.round, m, t.hovers, t.strokes, t.Total(), off_plan, elapsed);
        std::fflush(stdout);
      }
    }
  }
  if (Status s = ReplaceFile(args.out + "/rankings.csv", rows.str()); !s.ok()) {
    return Fail("human-time", s);
  }
  std::ostringstream table;
  table << kRankingTableHeader << "\n";
  std::printf("\n%-14s %3s %4s %8s %7s %8s %7s %7s\n", "env", "M", "n", "mean_s", "sd_s",
              "median_s", "min_s", "max_s");
  for (const auto& [m, v] : seconds_by_m) {
    const Describe d = DescribeSample(v);
    const double sd = d.se * std::sqrt(static_cast<double>(d.n));
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    char line[256];
    std::snprintf(line, sizeof(line), "%s,%d,%d,%.1f,%.1f,%.1f,%.1f,%.1f\n",
                  config->env.name.c_str(), m, d.n, d.mean, sd, d.median, *lo, *hi);
    table << line;
    std::printf("%-14s %3d %4d %8.1f %7.1f %8.1f %7.1f %7.1f\n", config->env.name.c_str(), m, d.n,
                d.mean, sd, d.median, *lo, *hi);
  }
  if (Status s = ReplaceFile(args.out + "/table.csv", table.str()); !s.ok()) {
    return Fail("human-time", s);
  }
  if (Status s = WriteHumanTimeBuild(args.out); !s.ok()) return Fail("human-time", s);
  std::printf("human-time: %u rankings -> %s/rankings.csv, %s/table.csv\n", served,
              args.out.c_str(), args.out.c_str());
  return 0;
}

}  // namespace

void AddHumanTimeCommand(CLI::App* app) {
  auto args = std::make_shared<HumanTimeArgs>();
  auto* cmd = app->add_subcommand(
      "human-time",
      "Modelled human seconds of the simulated human's rankings, performed by a scripted person "
      "in the labeling page (Chromium) and converted with the Keystroke-Level Model");
  cmd->add_option("captures", args->captures,
                  "captures of runs with their LabelFrame and StateMap topics (clrvis record)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--config", args->config, "the runs' config (env, simulated_human)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "folder for rankings.csv and table.csv")->required();
  cmd->add_option("--ranked-clusters", args->ranked_clusters,
                  "values of M to rank each map with (default: the config's)")
      ->delimiter(',')
      ->check(CLI::Range(2, 64));
  cmd->add_option("--inspect", args->inspect,
                  "states hovered in each cluster to rank before lassoing it")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  cmd->add_option("--rounds", args->rounds, "the rounds of each capture to rank (default: all)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--steering-b", args->klm.steering_b,
                  "seconds per unit of a lasso's steering index ds/W")
      ->capture_default_str();
  cmd->add_option("--keystroke", args->klm.keystroke, "KLM K, seconds")->capture_default_str();
  cmd->add_option("--mental", args->klm.mental, "KLM M, seconds")->capture_default_str();
  cmd->add_option("--node", args->node, "Node.js")->capture_default_str();
  cmd->add_option("--driver", args->driver, "the scripted person")->capture_default_str();
  cmd->add_option("--chromium", args->chromium, "the browser")->capture_default_str();
  cmd->add_flag("--compare", args->compare,
                "DRLHP's comparisons instead: a scripted person answers each round's pairs on the "
                "comparison page (comparisons.csv, compare_table.csv)");
  cmd->add_option("--pairs", args->pairs, "with --compare: pairs answered per round")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--keep", args->keep,
                "keep each ranking's plan, the driver's operations and a screenshot in --out");
  cmd->callback([args] { ExitCode() = RunHumanTime(*args); });
}

}  // namespace clrvis::cli
