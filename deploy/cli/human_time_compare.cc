// `clrvis human-time --compare`: the modelled seconds of DRLHP's comparisons, measured on the
// real comparison page. For every round of each capture it serves the pairs DRLHP's labeler
// would ask there (the round's own stream, --pairs of them; labeler/drlhp.h UniformPairs) with
// the comparison page's server, has the scripted person of
// labeler/web/tools/compare_time_driver.mjs answer each as the noise-free teacher would (the
// state of higher oracle reward is better), checks that the server received exactly those
// answers, and converts what the person did to seconds (ModelComparisonTime). Writes
// DIR/comparisons.csv (a row per round) and DIR/compare_table.csv (the seconds of a comparison:
// mean, s.d., min, max over rounds).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/child_process.h"
#include "core/files.h"
#include "core/random.h"
#include "deploy/cli/cli.h"
#include "deploy/cli/human_time_rounds.h"
#include "deploy/experiment/experiment_stats.h"
#include "deploy/experiment/human_time_tables.h"
#include "deploy/run/run_config.h"
#include "labeler/compare_server.h"
#include "labeler/drlhp.h"

namespace clrvis::cli {
namespace {

using namespace std::chrono_literals;

const char* TeachersChoice(double first, double second) {
  return first > second ? "left" : first < second ? "right" : "equal";
}

}  // namespace

int RunComparisonTime(const HumanTimeArgs& args,
                      const std::vector<std::vector<CapturedRound>>& captures) {
  auto config = LoadRunConfig(args.config);
  if (!config.ok()) return Fail("human-time", config.status(), 2);
  PageBox<PairAnswer> box;
  auto server = HumanCompareServer::Start({}, [&box](const PairAnswer& a) { return box.Put(a); });
  if (!server.ok()) return Fail("human-time", server.status());
  std::ostringstream rows;
  rows << "env,capture,round,pairs,looks,clicks,pointer_px,off_plan,mental_s,pointing_s,"
          "buttons_s,seconds,seconds_per_comparison\n";
  std::vector<double> per_comparison;
  uint32_t served = 0;
  for (size_t capture = 0; capture < captures.size(); ++capture) {
    for (const CapturedRound& round : captures[capture]) {
      if (!args.rounds.empty() && std::find(args.rounds.begin(), args.rounds.end(),
                                            static_cast<int>(round.round)) == args.rounds.end()) {
        continue;
      }
      // the states in id order, as the embedder sends a DRLHP round's; the round's own stream
      std::vector<size_t> order(round.points.size());
      for (size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return round.points[a].state_id < round.points[b].state_id;
      });
      std::mt19937_64 rng(SeedOf(config->env.seed, "drlhp", {round.round}));
      const auto drawn = UniformPairs(order.size(), args.pairs, &rng);
      std::vector<std::pair<uint64_t, uint64_t>> pairs;
      std::unordered_map<uint64_t, ComparedState> states;
      nlohmann::json choices = nlohmann::json::array();
      for (const auto& [a, b] : drawn) {
        const MapPoint& first = round.points[order[a]];
        const MapPoint& second = round.points[order[b]];
        pairs.emplace_back(first.state_id, second.state_id);
        choices.push_back(TeachersChoice(first.oracle_reward, second.oracle_reward));
        for (size_t i : {order[a], order[b]}) {
          states[round.points[i].state_id] = {round.states[i].png, round.states[i].state};
        }
      }
      const std::string tag = args.out + "/comparisons_" + std::to_string(served);
      if (Status s = ReplaceFile(tag + ".plan.json", nlohmann::json{{"choices", choices}}.dump());
          !s.ok()) {
        return Fail("human-time", s);
      }
      (*server)->SetPairs(served, pairs, std::move(states), {});
      std::vector<std::string> argv = {
          args.node,    args.compare_driver, "--url", (*server)->Url(),
          "--plan",     tag + ".plan.json",  "--out", tag + ".result.json",
          "--chromium", args.chromium};
      if (args.keep) {
        argv.insert(argv.end(), {"--screenshot", args.out + "/compare_round" +
                                                     std::to_string(round.round) + ".png"});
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
            Internal("the comparison page's driver failed on " + args.captures[capture] +
                     " round " + std::to_string(round.round) + " (" +
                     (exit ? DescribeExit(*exit) : "timed out") + "): see " + child.log_file));
      }
      const std::vector<PairAnswer> got = box.TakeAtLeast(pairs.size(), 10s);
      size_t off_plan = pairs.size() > got.size() ? pairs.size() - got.size() : 0;
      for (const PairAnswer& a : got) {
        const size_t k = static_cast<size_t>(a.index);
        off_plan += k >= pairs.size() || choices[k] != PairChoiceName(a.choice);
      }
      auto text = ReadFileUpTo(tag + ".result.json", 64 << 20);
      if (!text.ok()) return Fail("human-time", text.status());
      auto operations = OperationsFromJson(*text, tag + ".result.json");
      if (!operations.ok()) return Fail("human-time", operations.status());
      auto t = ModelComparisonTime(*operations, args.klm);
      if (!t.ok()) return Fail("human-time", t.status());
      if (!args.keep) {
        unlink((tag + ".plan.json").c_str());
        unlink((tag + ".result.json").c_str());
      }
      const double each = t->Total() / static_cast<double>(pairs.size());
      per_comparison.push_back(each);
      char line[512];
      std::snprintf(line, sizeof(line), "%s,%zu,%u,%zu,%d,%d,%.0f,%zu,%.2f,%.2f,%.2f,%.2f,%.3f\n",
                    config->env.name.c_str(), capture, round.round, pairs.size(), t->looks,
                    t->clicks, t->pointer_px, off_plan, t->mental, t->pointing, t->buttons,
                    t->Total(), each);
      rows << line;
      ++served;
      std::printf(
          "human-time: capture %zu round %u: %zu comparisons -> %.1f s, %.2f s each (%zu "
          "off the plan)\n",
          capture, round.round, pairs.size(), t->Total(), each, off_plan);
      std::fflush(stdout);
    }
  }
  if (per_comparison.empty()) return Fail("human-time", InvalidArgument("no round to compare"), 2);
  if (Status s = ReplaceFile(args.out + "/comparisons.csv", rows.str()); !s.ok()) {
    return Fail("human-time", s);
  }
  const Describe d = DescribeSample(per_comparison);
  const auto [lo, hi] = std::minmax_element(per_comparison.begin(), per_comparison.end());
  char table[512];
  std::snprintf(table, sizeof(table), "%s\n%s,%d,%d,%.3f,%.3f,%.3f,%.3f\n", kComparisonTableHeader,
                config->env.name.c_str(), d.n, args.pairs, d.mean,
                d.se * std::sqrt(static_cast<double>(d.n)), *lo, *hi);
  if (Status s = ReplaceFile(args.out + "/compare_table.csv", table); !s.ok()) {
    return Fail("human-time", s);
  }
  if (Status s = WriteHumanTimeBuild(args.out); !s.ok()) return Fail("human-time", s);
  std::printf(
      "human-time: a comparison takes %.2f s (%d rounds) -> %s/comparisons.csv, "
      "%s/compare_table.csv\n",
      d.mean, d.n, args.out.c_str(), args.out.c_str());
  return 0;
}

}  // namespace clrvis::cli
