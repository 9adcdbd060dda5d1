// `clrvis experiment` as a researcher runs it, on a tiny Reacher config: two seeds of CLRVis,
// DRLHP (equal human time) and oracle PPO, each a real `clrvis run` / `clrvis oracle`. The
// experiment is interrupted with Ctrl-C after its first job and run again: the finished job is
// not run again, the rest completes, and the folder holds the tidy results, the summary, the
// report and the figures (the t-SNE progression among them).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "tests/support/processes.h"

namespace clrvis {
namespace {

using namespace std::chrono_literals;
using testing::ReadFile;

off_t Size(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? st.st_size : -1;
}

using testing::TinyExperiment;

TEST(ExperimentTest, RunsResumesAndWritesTheFigures) {
  const std::string base = TinyExperiment("experiment", /*rounds=*/3);
  const std::string config = base + "/reacher.yaml", out = base + "/out";
  auto launch = [&] {
    auto p = testing::StartClrvis(
        "experiment " + config + " --seeds 2 --jobs 1 --status-every 2 --out " + out,
        base + "/experiment.log");
    EXPECT_TRUE(p.has_value());
    return std::move(*p);
  };
  std::string first_done;  // clrvis-s0's DONE: the seconds it took
  {
    ChildProcess first = launch();
    // (minutes under the asan preset on a loaded machine)
    const auto deadline = std::chrono::steady_clock::now() + 600s;
    while (Size(out + "/jobs/clrvis-s0/DONE") < 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(200ms);
    }
    ASSERT_GE(Size(out + "/jobs/clrvis-s0/DONE"), 0) << ReadFile(base + "/experiment.log");
    first_done = ReadFile(out + "/jobs/clrvis-s0/DONE");
    std::this_thread::sleep_for(1500ms);  // the next job is under way
    first.Signal(SIGINT);
    EXPECT_EQ(first.Wait(120s), std::optional<int>(130)) << ReadFile(base + "/experiment.log");
  }
  EXPECT_LT(Size(out + "/results.csv"), 0);  // not finished, no results yet
  const off_t first_job_log = Size(out + "/jobs/clrvis-s0/job.log");
  ChildProcess second = launch();
  ASSERT_EQ(second.Wait(600s), std::optional<int>(0)) << ReadFile(base + "/experiment.log");
  // its progress lines name each running job's rounds and env steps, and never promise the end
  // in 0 s while a job runs
  const std::string progress = ReadFile(base + "/experiment.log");
  EXPECT_NE(progress.find(" rounds, "), std::string::npos) << progress;
  EXPECT_NE(progress.find(" steps)"), std::string::npos) << progress;
  EXPECT_EQ(progress.find("ETA 0 s"), std::string::npos) << progress;
  // the finished job did not run again: its log and its DONE are as they were
  EXPECT_EQ(Size(out + "/jobs/clrvis-s0/job.log"), first_job_log);
  EXPECT_EQ(ReadFile(out + "/jobs/clrvis-s0/DONE"), first_done);
  for (const char* job : {"drlhp-s0", "oracle-s0", "clrvis-s1", "drlhp-s1", "oracle-s1"}) {
    EXPECT_GE(Size(out + "/jobs/" + job + "/DONE"), 0) << job;
  }

  // results.csv: every method and seed, CLRVis and DRLHP with one row per round and one for
  // x = 0 (round -1: the initial policy's return, the same for both methods of a seed)
  std::map<std::string, std::set<std::string>> rounds;  // "method seed" -> iterations
  std::istringstream results(ReadFile(out + "/results.csv"));
  std::string line;
  std::getline(results, line);
  EXPECT_EQ(line,
            "method,env,seed,round,human_seconds,env_steps,oracle_return,heldout_agreement,"
            "heldout_agreement_top");
  std::map<std::string, double> last_human;
  std::map<std::string, std::string> initial;  // "method seed" -> the x = 0 return
  while (std::getline(results, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 9u) << line;
    EXPECT_EQ(f[1], "reacher");
    // the reward model's agreement on a round's new states: none before the first fit (and
    // none for the oracle), a fraction of the pairs after it
    if (f[0] == "oracle" || f[3] == "0" || f[3] == "-1") {
      EXPECT_EQ(f[7], "nan") << line;
    } else {
      EXPECT_GT(std::stod(f[7]), 0.0) << line;
      EXPECT_LE(std::stod(f[7]), 1.0) << line;
    }
    rounds[f[0] + " " + f[2]].insert(f[3]);
    last_human[f[0] + " " + f[2]] = std::stod(f[4]);
    if (f[3] == "-1") {
      EXPECT_EQ(f[4], "0.000") << line;
      initial[f[0] + " " + f[2]] = f[6];
    }
  }
  for (const char* m : {"clrvis", "drlhp"}) {
    for (const char* seed : {"0", "1"}) {
      EXPECT_EQ(rounds[std::string(m) + " " + seed].size(), 4u) << m << " seed " << seed;
    }
  }
  for (const char* seed : {"0", "1"}) {
    EXPECT_EQ(initial[std::string("clrvis ") + seed], initial[std::string("drlhp ") + seed]);
  }
  EXPECT_GT(rounds["oracle 0"].size(), 10u);
  EXPECT_GT(rounds["oracle 1"].size(), 10u);
  // short-term mode: DRLHP spends the human seconds CLRVis does (45 s a round, 3 s a comparison)
  EXPECT_DOUBLE_EQ(last_human["clrvis 0"], 135.0);
  EXPECT_DOUBLE_EQ(last_human["drlhp 0"], 135.0);
  // the summary over seeds, the report and the figures
  EXPECT_NE(ReadFile(out + "/summary.csv").find("clrvis,2,135.000,15360,"), std::string::npos)
      << ReadFile(out + "/summary.csv");
  const std::string report = ReadFile(out + "/report.md");
  EXPECT_NE(report.find("| clrvis | 3 | 135 |"), std::string::npos) << report;
  EXPECT_NE(report.find("DRLHP's best mean return"), std::string::npos) << report;
  EXPECT_NE(report.find("The reward model's agreement with the oracle"), std::string::npos)
      << report;
  // the maps' neighbour reward gap, every round of both CLRVis seeds
  EXPECT_NE(report.find("| round | gap ratio (mean over seeds) |"), std::string::npos) << report;
  for (const char* round : {"\n| 0 | ", "\n| 1 | ", "\n| 2 | "}) {
    const size_t at = report.find(round, report.find("| round | gap ratio"));
    ASSERT_NE(at, std::string::npos) << round << report;
    EXPECT_NE(report.substr(at, 60).find(" | 2 | "), std::string::npos) << report.substr(at, 60);
  }
  // ... and seed by seed in maps.csv: a row per CLRVis seed and round, none for DRLHP's
  const std::string maps = ReadFile(out + "/maps.csv");
  EXPECT_EQ(
      maps.rfind("method,env,seed,round,states,mean_oracle_reward,neighbour_gap,gap_ratio\n", 0),
      0u)
      << maps;
  for (const char* row : {"\nclrvis,reacher,0,0,", "\nclrvis,reacher,1,2,"}) {
    EXPECT_NE(maps.find(row), std::string::npos) << row << maps;
  }
  EXPECT_EQ(maps.find("\ndrlhp"), std::string::npos) << maps;
  for (const char* png : {"return_vs_human_seconds.png", "return_vs_env_steps.png",
                          "tsne_progression.png", "end_behaviour.png"}) {
    EXPECT_GT(Size(out + "/" + png), 10000) << png;
  }
  // every run's metrics.csv has its header once, the interrupted and resumed one too
  for (const char* job : {"clrvis-s0", "drlhp-s0", "clrvis-s1", "drlhp-s1"}) {
    const std::string metrics = ReadFile(out + "/jobs/" + job + "/run/metrics.csv");
    size_t headers = 0;
    for (size_t at = metrics.find("round,"); at != std::string::npos;
         at = metrics.find("round,", at + 1)) {
      ++headers;
    }
    EXPECT_EQ(headers, 1u) << job << ":\n" << metrics;
  }
  // the maps behind the progression: each state with its position, oracle and learned reward
  const std::string map = ReadFile(out + "/jobs/clrvis-s0/run/maps/round_002.csv");
  EXPECT_EQ(map.rfind("state_id,x,y,oracle_reward,learned_reward\n", 0), 0u);
  EXPECT_EQ(std::count(map.begin(), map.end(), '\n'), 301);

  // the finished folder asked for something else: refused, and nothing in it changes
  const std::string before = ReadFile(out + "/results.csv");
  auto changed = testing::StartClrvis(
      "experiment " + config + " --seeds 2 --clrvis-rounds 4 --out " + out, base + "/refused.log");
  ASSERT_TRUE(changed.has_value());
  EXPECT_EQ(changed->Wait(60s), std::optional<int>(2));
  EXPECT_NE(ReadFile(base + "/refused.log").find("the finished job clrvis-s0 ran another config"),
            std::string::npos)
      << ReadFile(base + "/refused.log");
  EXPECT_EQ(ReadFile(out + "/results.csv"), before);
  EXPECT_EQ(ReadFile(out + "/jobs/clrvis-s0/config.yaml").find("rounds: 4"), std::string::npos);
}

// The paper's long-term figure runs CLRVis longer than DRLHP: --clrvis-rounds gives the CLRVis
// runs more rounds and leaves the DRLHP runs at the config's. Run again with the same arguments
// into a fresh folder, the experiment gives the same results.csv and summary.csv, byte for byte.
TEST(ExperimentTest, ClrvisRoundsRunsClrvisLongerThanDrlhpAndARerunGivesTheSameResults) {
  const std::string base = TinyExperiment("experiment_rounds", /*rounds=*/2);
  auto run = [&](const std::string& out) {
    const std::string args = "experiment " + base + "/reacher.yaml --seeds 1 --no-oracle " +
                             "--no-figures --clrvis-rounds 3 --out " + out;
    auto p = testing::StartClrvis(args, out + ".log");
    ASSERT_TRUE(p.has_value());
    ASSERT_EQ(p->Wait(600s), std::optional<int>(0)) << ReadFile(out + ".log");
  };
  const std::string out = base + "/out", again = base + "/again";
  run(out);
  std::map<std::string, int> rows;
  std::istringstream results(ReadFile(out + "/results.csv"));
  std::string line;
  std::getline(results, line);
  while (std::getline(results, line)) ++rows[line.substr(0, line.find(','))];
  EXPECT_EQ(rows["clrvis"], 4) << ReadFile(out + "/results.csv");  // with x = 0
  EXPECT_EQ(rows["drlhp"], 3) << ReadFile(out + "/results.csv");
  EXPECT_NE(ReadFile(out + "/summary.csv").find("clrvis,2,135.000,15360,"), std::string::npos)
      << ReadFile(out + "/summary.csv");
  run(again);
  EXPECT_EQ(ReadFile(again + "/results.csv"), ReadFile(out + "/results.csv"));
  EXPECT_EQ(ReadFile(again + "/summary.csv"), ReadFile(out + "/summary.csv"));
}

TEST(ExperimentTest, TheBreakEvenSweepFindsWhenARankingCostsTooMuch) {
  const std::string base = TinyExperiment("experiment_break_even", /*rounds=*/2);
  const std::string out = base + "/out", table = base + "/table.csv";
  std::ofstream(table) << "env,ranked_clusters,rankings,mean_s,sd_s,median_s,min_s,max_s\n"
                          "reacher,2,3,41.5,1,41,40,43\nswimmer,2,3,99,1,99,99,99\n";
  auto p = testing::StartClrvis("experiment " + base +
                                    "/reacher.yaml --mode break-even "
                                    "--seeds 2 --ranked-clusters 2,3 --drlhp-per-round 2,8 "
                                    "--human-time " +
                                    table + " --out " + out,
                                out + ".log");
  ASSERT_TRUE(p.has_value());
  ASSERT_EQ(p->Wait(900s), std::optional<int>(0)) << ReadFile(out + ".log");
  // the jobs: each M charged its modelled seconds (the config's where there is none)
  EXPECT_NE(ReadFile(out + "/jobs/clrvis-m2-s1/config.yaml").find("seconds_per_ranking: 41.5"),
            std::string::npos);
  EXPECT_NE(ReadFile(out + "/jobs/drlhp-r8-s0/config.yaml").find("clrvis_seconds_per_round: 24"),
            std::string::npos);
  std::istringstream budgets(ReadFile(out + "/drlhp_budgets.csv"));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(budgets, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u) << ReadFile(out + "/drlhp_budgets.csv");
  EXPECT_EQ(lines[1].rfind("2,6.0,2,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("8,24.0,2,", 0), 0u) << lines[2];
  std::istringstream m(ReadFile(out + "/break_even.csv"));
  lines.clear();
  while (std::getline(m, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u) << ReadFile(out + "/break_even.csv");
  EXPECT_EQ(lines[1].rfind("2,2,", 0), 0u) << lines[1];
  EXPECT_NE(lines[1].find(",41.5,"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find(",nan,"), std::string::npos) << "M = 3 has no model: " << lines[2];
  const std::string report = ReadFile(out + "/report.md");
  EXPECT_NE(report.find("## Break-even human time of a ranking"), std::string::npos) << report;
  EXPECT_NE(report.find("| 3 | 2 |"), std::string::npos) << report;
  EXPECT_GT(Size(out + "/break_even.png"), 1000) << ReadFile(out + ".log");
  EXPECT_GT(Size(out + "/return_vs_human_seconds.png"), 1000);
}

// The ablations run for real: each variant's runs end, and what it takes out shows in its maps:
// round 0 (no reward model yet) is mapped alike by full CLRVis and both one-block variants, the
// next round's maps differ from full CLRVis's, and without the mixed policy even round 0's
// states differ.
TEST(ExperimentTest, TheAblationsRunAndTakeOutWhatTheySay) {
  const std::string base = TinyExperiment("experiment_ablation", /*rounds=*/2);
  const std::string out = base + "/out";
  auto p = testing::StartClrvis("experiment " + base +
                                    "/reacher.yaml --mode ablation --seeds 1 --jobs 2 "
                                    "--no-figures --out " +
                                    out,
                                out + ".log");
  ASSERT_TRUE(p.has_value());
  ASSERT_EQ(p->Wait(900s), std::optional<int>(0)) << ReadFile(out + ".log");
  auto map = [&](const std::string& job, int round) {
    return ReadFile(out + "/jobs/" + job + "-s0/run/maps/round_00" + std::to_string(round) +
                    ".csv");
  };
  ASSERT_FALSE(map("clrvis", 1).empty()) << ReadFile(out + ".log");
  EXPECT_EQ(map("clrvis-reward", 0), map("clrvis", 0));
  EXPECT_EQ(map("clrvis-contrastive", 0), map("clrvis", 0));
  EXPECT_NE(map("clrvis-reward", 1), map("clrvis", 1));
  EXPECT_NE(map("clrvis-contrastive", 1), map("clrvis", 1));
  EXPECT_NE(map("clrvis-nomix", 0), map("clrvis", 0));
  const std::string report = ReadFile(out + "/report.md");
  for (const char* row : {"| clrvis | clrvis-nomix | 1 |", "| clrvis | clrvis-contrastive | 1 |",
                          "| clrvis | clrvis-reward | 1 |"}) {
    EXPECT_NE(report.find(row), std::string::npos) << row << "\n" << report;
  }
}

// DRLHP at its strongest, for real: its learner fits an ensemble of 3 and its labeler asks the
// pairs they dispute most, from round 1 on (round 0 has no reward model yet).
TEST(ExperimentTest, DrlhpAsksWhatItsEnsembleDisputes) {
  const std::string base = TinyExperiment("experiment_disagreement", /*rounds=*/2);
  const std::string out = base + "/out";
  auto p = testing::StartClrvis("experiment " + base +
                                    "/reacher.yaml --seeds 1 --no-oracle --no-figures "
                                    "--drlhp-selection disagreement --drlhp-epochs-per-round 5 "
                                    "--jobs 2 --out " +
                                    out,
                                out + ".log");
  ASSERT_TRUE(p.has_value());
  ASSERT_EQ(p->Wait(900s), std::optional<int>(0)) << ReadFile(out + ".log");
  const std::string labeler = ReadFile(out + "/jobs/drlhp-s0/run/logs/labeler.log");
  EXPECT_EQ(labeler.find("round 0: 15 DRLHP comparisons (the most disputed"), std::string::npos)
      << labeler;
  EXPECT_NE(labeler.find("round 1: 15 DRLHP comparisons (the most disputed of 150 by 3 reward "
                         "models)"),
            std::string::npos)
      << labeler;
  const std::string config = ReadFile(out + "/jobs/drlhp-s0/config.yaml");
  EXPECT_NE(config.find("ensemble: 3"), std::string::npos) << config;
  EXPECT_NE(config.find("epochs_per_round: 5"), std::string::npos) << config;
}

// The noise sweep: a noisy human's runs end and rank otherwise than the noise-free one.
TEST(ExperimentTest, TheNoiseSweepRunsAHumanWhoErrs) {
  const std::string base = TinyExperiment("experiment_noise", /*rounds=*/2);
  const std::string out = base + "/out";
  auto p = testing::StartClrvis("experiment " + base +
                                    "/reacher.yaml --mode noise --noise-levels 0,30 --seeds 1 "
                                    "--jobs 2 --no-figures --out " +
                                    out,
                                out + ".log");
  ASSERT_TRUE(p.has_value());
  ASSERT_EQ(p->Wait(900s), std::optional<int>(0)) << ReadFile(out + ".log");
  const std::string noisy = ReadFile(out + "/jobs/clrvis-n30-s0/config.yaml");
  EXPECT_NE(noisy.find("swap: 0.3"), std::string::npos) << noisy;
  EXPECT_NE(noisy.find("mix: 0.3"), std::string::npos) << noisy;
  // the same first map, another ranking of it
  auto file = [&](const std::string& job, const std::string& name) {
    return ReadFile(out + "/jobs/" + job + "-s0/run/" + name);
  };
  EXPECT_EQ(file("clrvis-n30", "maps/round_000.csv"), file("clrvis", "maps/round_000.csv"));
  const std::string report = ReadFile(out + "/report.md");
  EXPECT_NE(report.find("| clrvis-n30 | drlhp | 1 |"), std::string::npos) << report;
  EXPECT_NE(report.find("| clrvis | drlhp | 1 |"), std::string::npos) << report;
}

}  // namespace
}  // namespace clrvis
